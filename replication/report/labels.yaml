# What the report calls the identifiers of the results tables: one table for every name a reader meets
# (column names, quantity names, design and controller names). Each: label (what the reader sees), unit
# ("-" for a pure number, "" for text) and a one-line description (the label's tooltip and the glossary).
# replication.report.labels reads it; a name the report shows and this table lacks is an error in the tests.
names:
  # designs and controllers
  eq40: {label: "Eq. 40", unit: "", description: "the reduced second-order controller printed as Eq. 40"}
  eq44: {label: "Eq. 44", unit: "", description: "the modified controller printed as Eq. 44"}
  ours: {label: "our DK design", unit: "", description: "our own DK-iteration design with the printed weights (Sec. 4.3)"}
  dk_box: {label: "DK design (redesign)", unit: "", description: "the redesign's DK-iteration controller at the box it reached (complex cover of the real parameters)"}
  weights: {label: "weights", unit: "", description: "the redesign's weights and what they allow"}
  bisection: {label: "box bisection", unit: "", description: "the search for the largest box at which DK-iteration reaches RP mu < 1"}
  # reading axes as columns
  plant_parameters: {label: "plant parameters", unit: "", description: "reading plant_parameters: printed Eqs. 31-36 or computed"}
  lambdas: {label: "lambdas", unit: "", description: "reading lambdas"}
  normalisation: {label: "normalisation", unit: "", description: "reading normalisation"}
  beam_data: {label: "beam data", unit: "", description: "reading beam_data"}
  payload_term: {label: "payload term", unit: "", description: "reading payload_term"}
  damping: {label: "damping ζ", unit: "-", description: "reading damping: the modal damping ratio"}
  loop: {label: "loop", unit: "", description: "reading loop: how the 2 x 2 controller closes around the arm"}
  arm_model: {label: "arm model", unit: "", description: "reading arm_model: the printed Eqs. 1-17 or the consistent Lagrangian arm"}
  uncertainty_weight: {label: "uncertainty weight", unit: "", description: "reading uncertainty_weight: W_m of Eq. 38 or a fitted cover"}
  # redesign quantities
  design_box: {label: "design box", unit: "-", description: "relative half-width of the parameter box the design was made for"}
  order: {label: "order", unit: "states", description: "number of controller states"}
  nominal_stability: {label: "nominal stability", unit: "", description: "stability of the nominal closed loop on the three-mode arm"}
  rp_mu: {label: "RP μ", unit: "-", description: "peak robust-performance mu (upper bound) of the closed loop"}
  np_mu: {label: "NP", unit: "-", description: "peak nominal performance, sigma-bar(W_p S)"}
  rs_mu_complex: {label: "RS μ (complex cover)", unit: "-", description: "peak robust-stability mu with the real parameters covered by complex blocks"}
  rs_margin_lower: {label: "RS margin, certified", unit: "box", description: "robstab's certified lower end of the stability margin, in units of the box"}
  rs_margin_upper: {label: "RS margin, confirmed upper end", unit: "box", description: "a destabilising parameter set found at this size of the box (confirmed by substitution)"}
  mc_stable_fraction: {label: "Monte Carlo: stable fraction", unit: "-", description: "fraction of the random draws from the box whose closed loop is stable"}
  mc_spec_fraction: {label: "Monte Carlo: spec fraction", unit: "-", description: "fraction of the random draws that meet the step spec of Eq. 39"}
  overshoot: {label: "overshoot", unit: "%", description: "step overshoot of the hub angle, nominal arm"}
  rise_time: {label: "rise time", unit: "s", description: "10-90 % rise time of the hub angle, nominal arm"}
  ss_error: {label: "steady-state error", unit: "deg", description: "theta_d - theta(inf), exact final value"}
  peak_torque: {label: "peak torque", unit: "N m", description: "largest |tau| of the step"}
  peak_tip: {label: "peak tip deflection", unit: "m", description: "largest |y(l)| of the step"}
  spec_met: {label: "spec of Eq. 39 met", unit: "", description: "overshoot, rise time and steady-state error within the spec"}
  within_budget: {label: "within torque budget", unit: "", description: "peak torque within the stated budget"}
  worst_corner_overshoot: {label: "worst corner: overshoot", unit: "%", description: "largest overshoot over the corners of the box"}
  worst_corner_peak_torque: {label: "worst corner: peak torque", unit: "N m", description: "largest peak torque over the corners of the box"}
  worst_stable_corner_overshoot: {label: "worst stable corner: overshoot", unit: "%", description: "largest overshoot over the stable corners"}
  worst_stable_corner_peak_torque: {label: "worst stable corner: peak torque", unit: "N m", description: "largest peak torque over the stable corners"}
  mode_shift: {label: "third-mode frequency shift", unit: "-", description: "relative shift of the first two frequencies when the third mode is added"}
  W_p: {label: "W_p bandwidth ω_B", unit: "rad/s", description: "the bandwidth of the performance weight of Eq. 39's template"}
  W_u: {label: "input weight W_u", unit: "1/(N m)", description: "the control-effort weight (not given by the paper)"}
  W_a: {label: "third-mode cover W_a", unit: "", description: "the additive weight that covers the third mode's contribution"}
  compatibility_limit: {label: "weight compatibility bound", unit: "-", description: "the least max(|W_p S|, |W_m T|) any controller can reach (S + T = I)"}
  np_achievable: {label: "best achievable NP", unit: "-", description: "NP of an H-infinity design for nominal performance alone"}
  largest_box: {label: "largest box reached", unit: "-", description: "largest box at which DK-iteration reached RP mu < 1"}
  undecided_box: {label: "undecided box", unit: "-", description: "a box where RP mu lies within TolPerf of 1 (the bisection stops)"}
  # bisection columns
  step: {label: "step", unit: "", description: "bisection step"}
  box: {label: "box", unit: "-", description: "relative half-width of the parameter box"}
  rs_mu: {label: "RS μ", unit: "-", description: "peak robust-stability mu"}
  k_order: {label: "controller order", unit: "states", description: "order of the K-step controller"}
  converged: {label: "converged", unit: "", description: "DK-iteration stopped on two iterations without a TolPerf improvement"}
  reached: {label: "RP reached", unit: "", description: "yes: RP mu < 1 - TolPerf; no: > 1 + TolPerf; undecided between"}
  # stage tables
  iteration: {label: "iteration", unit: "", description: "DK-iteration number"}
  gamma: {label: "K-step γ", unit: "-", description: "H-infinity level of the K-step"}
  peak_mu: {label: "peak μ", unit: "-", description: "peak mu upper bound of the iterate's closed loop"}
  peak_omega: {label: "at ω", unit: "rad/s", description: "frequency of the peak mu"}
  d_order: {label: "D-scale order", unit: "states", description: "order of the fitted D-scalings"}
  seconds: {label: "time", unit: "s", description: "wall time of the iteration"}
  index: {label: "index", unit: "", description: "mode or singular-value number"}
  hsv: {label: "Hankel singular value", unit: "-", description: "Hankel singular value of our controller"}
  controller: {label: "controller", unit: "", description: "which controller"}
  pair: {label: "loop pair", unit: "", description: "the pair K_ij G*_ij of Eqs. 42-43"}
  max_real: {label: "max Re of the poles", unit: "1/s", description: "largest real part of the closed-loop poles at unit gain"}
  class: {label: "stability", unit: "", description: "stable, marginal (poles on the axis) or unstable"}
  quantity: {label: "quantity", unit: "", description: "what is computed"}
  value: {label: "value", unit: "", description: "the computed value"}
  text: {label: "result", unit: "", description: "the computed category or truth value"}
  evidence: {label: "evidence", unit: "", description: "what the value rests on"}
  unit: {label: "unit", unit: "", description: "the value's unit"}
  design: {label: "design", unit: "", description: "which design"}
  closed_loop: {label: "closed loop", unit: "", description: "stability of the nominal closed loop"}
  max_real_pole: {label: "max Re p", unit: "1/s", description: "largest real part of the closed-loop poles"}
  np: {label: "NP", unit: "-", description: "peak sigma-bar(W_p S)"}
  rs: {label: "RS μ", unit: "-", description: "peak mu of N_11 (first Delta reading)"}
  rp: {label: "RP μ", unit: "-", description: "peak mu of N (first readings)"}
  wmt: {label: "‖W_m T‖∞", unit: "-", description: "H-infinity norm of W_m T (output side)"}
  ks: {label: "‖K S‖∞", unit: "N m/rad", description: "H-infinity norm of K S"}
  margin_lower: {label: "margin, certified", unit: "box", description: "robstab: every plant within this size of the box is stable (mixed-mu certificate)"}
  margin_upper: {label: "margin, confirmed upper end", unit: "box", description: "robstab: a destabilising parameter set of this size (confirmed by substitution)"}
  mu_upper: {label: "mixed-μ upper bound", unit: "-", description: "peak mixed-mu upper bound of the whole box"}
  peak_frequency: {label: "peak at ω", unit: "rad/s", description: "where the mixed-mu bound peaks"}
  crossing_frequency: {label: "crossing at ω", unit: "rad/s", description: "where the destabilising pole crosses the axis"}
  destabilizing: {label: "destabilising parameters", unit: "", description: "the destabilising parameter set"}
  box_split: {label: "branch and bound", unit: "", description: "what splitting the box concluded"}
  family: {label: "family", unit: "", description: "PID, PD, PI or P: which limit of the search won"}
  kp: {label: "K_p", unit: "N m/rad", description: "proportional gain"}
  ki: {label: "K_i", unit: "N m/(rad s)", description: "integral gain"}
  kd: {label: "K_d", unit: "N m s/rad", description: "derivative gain"}
  N: {label: "N", unit: "rad/s", description: "derivative filter bandwidth"}
  itae: {label: "ITAE", unit: "rad s²", description: "integral of time times absolute error"}
  budget: {label: "torque budget", unit: "N m", description: "the peak-torque budget of the search"}
  stability: {label: "stability", unit: "", description: "stability of the closed loop"}
  stable: {label: "stable", unit: "", description: "closed loop stable"}
  max_re_pole: {label: "max Re p", unit: "1/s", description: "largest real part of the closed-loop poles"}
  at_edge: {label: "at the box edge", unit: "", description: "gains on a finite edge of the search box (a finding about the box, not a result)"}
  n_stabilising: {label: "stabilising PIDs found", unit: "", description: "how many stabilising controllers the search found"}
  least_peak_torque: {label: "least peak torque", unit: "N m", description: "the least peak torque among the stabilising PIDs"}
  # time-response quantities
  overshoot_nominal: {label: "overshoot", unit: "%", description: "step overshoot, nominal plant"}
  rise_time_nominal: {label: "rise time", unit: "s", description: "rise time, nominal plant"}
  settling_time_nominal: {label: "settling time", unit: "s", description: "2 % settling time, nominal plant"}
  ss_error_nominal: {label: "steady-state error", unit: "deg", description: "exact steady-state error, nominal plant"}
  peak_torque_nominal: {label: "peak torque", unit: "N m", description: "largest |tau| of the step, nominal plant"}
  # synthesis quantities
  synthesis_peak_mu: {label: "peak μ of our design", unit: "-", description: "peak RP mu of our DK design"}
  reduced_vs_eq40: {label: "reduction vs Eq. 40", unit: "-", description: "relative difference of our 2nd-order reduction from Eq. 40"}
  reduction_accurate: {label: "reduction accurate", unit: "", description: "whether the reductions keep the full controller's response (Fig. 15)"}
  ucover_over_eq38_max: {label: "ucover over Eq. 38", unit: "-", description: "how much the fitted cover exceeds W_m of Eq. 38 at most"}
  # Monte Carlo columns
  n: {label: "plants", unit: "", description: "number of draws"}
  fraction_stable: {label: "fraction stable", unit: "-", description: "fraction of draws with a stable closed loop"}
  peak_WpS_median: {label: "peak |W_p S|, median", unit: "-", description: "median over the stable draws"}
  peak_WpS_p95: {label: "peak |W_p S|, 95 %", unit: "-", description: "95th percentile over the stable draws"}
  peak_torque_median: {label: "peak torque, median", unit: "N m", description: "median over the stable draws of the loop with a torque"}
  peak_torque_p95: {label: "peak torque, 95 %", unit: "N m", description: "95th percentile over the stable draws"}
