# Root causes: the few findings that explain most failing claims (the report's first screen).
#
# Each cause is one sentence whose numbers the run fills in, the claims it explains, and where its evidence
# is. Which claims a cause explains is declared here and nowhere else; the report lists a failing claim (a
# literal or best status discrepant or contradicted) that no cause whose condition holds explains as
# *unexplained*. A cause whose condition does not hold in a run (e.g. other weights in config) is not shown.
#
# Fields
#   id, title        a short name and a headline
#   sentence         text with {fact} placeholders (Python format fields), filled from the run's tables
#   facts            name -> where the number comes from:
#                      table: results table, "<stage>" (results/<stage>/quantities.csv) or "<stage>/<name>"
#                             (results/<stage>/<name>.csv, one of replication.report.causes.FACT_TABLES)
#                      where: column -> value filters (the reading axes not named are taken at the literal
#                             reading: "*" or their first configured option; "any": every option)
#                      column: the column read (default: value, or text when the row holds text)
#                      reduce: min | max over the matching rows (default: exactly one row must match)
#                      format: a Python format spec for the sentence (default: the value as text)
#                    or registry: a claim id (its printed value; published values live only in the registry)
#   holds            the condition under which the cause applies: {fact, op (== != < <= > >=), than: a number,
#                    a text or another fact's name}; every condition in the list must hold
#   explains         claim ids
#   evidence         a report anchor (#claim-..., #figures, #tables ...) and a results table, for the reader
causes:
- id: weights_incompatible
  title: The printed weights cannot be met together
  sentence: >-
    S + T = I gives max(|W_p S|, |W_m T|) ≥ |W_p| |W_m| / (|W_p| + |W_m|) for every controller; with W_p of
    Eq. 39 and W_m of Eq. 38 this bound is {limit0} at ω = 0, so ‖W_p S‖∞ ≤ 1 and ‖W_m T‖∞ ≤ 1 cannot hold
    together: no controller achieves NP with the printed ‖W_m T‖∞ = {wmt_printed}, nor RP (μ ≥ both) nor
    "all achieved", and the DK-iteration of Sec. 4.3 cannot reach μ < 1 (ours ends at peak μ {dk_mu}).
  facts:
    limit0: {table: mu, where: {quantity: weight_limit_at_0}, format: ".3g"}
    jointly: {table: mu, where: {quantity: np_rs_jointly_possible}, column: text}
    wmt_printed: {registry: fig10.WmT}
    dk_mu: {table: synthesis, where: {quantity: synthesis_peak_mu}, reduce: min, format: ".4g"}
  holds:
  - {fact: jointly, op: "==", than: "false"}
  - {fact: limit0, op: ">", than: 1}
  explains: [fig10.weights_compatible, fig10.WmT, fig10.RP, fig10.all, dk.order, fig15.reduction]
  evidence: {anchor: "#claim-fig10.weights_compatible", table: results/mu/limit.csv}

- id: wp_low_frequency
  title: W_p of Eq. 39 asks for integral action that Eq. 44 does not have
  sentence: >-
    |W_p(0)| = {wp0}, so NP needs σ̄(S(0)) ≤ 1/{wp0}; Eq. 44 is {k44} (no pole at s = 0), so S(0) is not
    that small and NP = ‖W_p S‖∞ = {np}.
  facts:
    wp0: {table: mu, where: {quantity: wp_at_0}, format: ".4g"}
    np: {table: mu, where: {quantity: np_peak}, format: ".4g"}
    k44: {table: controllers, where: {quantity: eq44_stability}, column: text}
  holds:
  - {fact: np, op: ">", than: 1}
  - {fact: k44, op: "==", than: "stable"}
  explains: [fig10.NP]
  evidence: {anchor: "#claim-fig10.NP", table: results/mu/quantities.csv}

- id: wm_low_frequency
  title: W_m of Eq. 38 forbids tracking at low frequency
  sentence: >-
    |W_m(0)| = {wm0}, so RS (μ of N₁₁ = W_m T₁ below 1, Eq. 25) needs σ̄(T₁) ≤ 1/{wm0} where the loop should
    track; with Eq. 44 RS μ is {rs} (ζ = 0, where the undamped resonance adds to it) and {rs_damped} with the
    most damping configured, and the margin of Sec. 4.3, 1/μ, is far below the printed {margin_printed}.
  facts:
    wm0: {table: mu, where: {quantity: wm_at_0}, format: ".4g"}
    margin_printed: {registry: fig10.margin}
    rs: {table: mu, where: {quantity: rs_peak}, format: ".4g"}
    rs_damped: {table: mu, where: {quantity: rs_peak, damping: any}, reduce: min, format: ".4g"}
  holds:
  - {fact: rs_damped, op: ">", than: 1}
  explains: [fig10.RS, fig10.margin]
  evidence: {anchor: "#claim-fig10.RS", table: results/mu/curves.csv}

- id: eq44_single_torque
  title: Eq. 44 does not stabilise the single-torque arm
  sentence: >-
    On the arm the paper models (one torque τ = u₁ + u₂, measuring θ and y(l)) the loop with Eq. 44 has
    max Re p = {p_printed} (printed arm) and {p_consistent} (consistent arm): no step response exists, and the
    step claims of Figs. 11–12 are contradicted on it. The loop of Eq. 41, where Eq. 44 is stable
    (max Re p = {p_literal}), has no angle θ to step.
  facts:
    p_printed: {table: mu/controllers, where: {controller: eq44, loop: physical, arm_model: printed},
                column: max_real_pole, format: ".3g"}
    p_consistent: {table: mu/controllers, where: {controller: eq44, loop: physical, arm_model: consistent},
                   column: max_real_pole, format: ".3g"}
    p_literal: {table: mu/controllers, where: {controller: eq44, loop: literal}, column: max_real_pole,
                format: ".3g"}
  holds:
  - {fact: p_printed, op: ">", than: 0}
  - {fact: p_literal, op: "<", than: 0}
  explains: [spec.overshoot, spec.rise_time, spec.ss_error, fig11.nominal_spec, fig11.perturbed_spec,
             fig12.suppressed]
  evidence: {anchor: "#claim-spec.overshoot", table: results/mu/controllers.csv}

- id: zeta_zero
  title: With ζ = 0 the loops have poles on the imaginary axis
  sentence: >-
    The model has no damping, so G(s) is {g_class} (poles on the imaginary axis) and the closed loop with
    Eq. 44 keeps poles at Re p = {cl_re}: the stability claims of G, K̂G and Fig. 9 turn on rounding-level real
    parts. Which of them a damping the paper does not have rescues is listed under "Reproduced only under
    another reading".
  facts:
    g_class: {table: plants, where: {quantity: G_stability}, column: text}
    cl_re: {table: mu/controllers, where: {controller: eq44, loop: literal}, column: max_real_pole, format: ".3g"}
  holds:
  - {fact: g_class, op: "!=", than: "stable"}
  explains: [ns.G, ns.K_hat_G, fig9.stable]
  evidence: {anchor: "#claim-ns.G", table: results/plants/poles.csv}

- id: wm_no_cover
  title: W_m of Eq. 38 does not cover the corner plants
  sentence: >-
    The relative errors of the {n_plants} corner plants of Eq. 37 exceed |W_m(jω)| of Eq. 38 (entry by entry)
    by up to a factor {ratio} at ζ = 0, where they are unbounded at the undamped perturbed poles, and still
    by {ratio_damped} with the most damping configured: W_m is not the uncertainty bound Sec. 4.2 says it is.
  facts:
    n_plants: {table: plants, where: {quantity: n_distinct_corner_plants}, format: ".0f"}
    ratio: {table: uncertainty, where: {quantity: max_ratio_l1_W_m}, format: ".0f"}
    ratio_damped: {table: uncertainty, where: {quantity: max_ratio_l1_W_m, damping: any}, reduce: min,
                   format: ".3g"}
    bounds: {table: uncertainty, where: {quantity: W_m_bounds_all}, column: text}
  holds:
  - {fact: bounds, op: "==", than: "false"}
  explains: [eq38.bounds, fig6.coincide]
  evidence: {anchor: "#claim-eq38.bounds", table: results/uncertainty/violations.csv}

- id: printed_orders
  title: The printed controllers have more states than the text says
  sentence: >-
    As printed, Eq. 40 has McMillan degree {d40} and Eq. 44 {d44}, not the {o40} and {o44} of the text: the
    residues at the poles of their common denominators have rank 2 (their second singular values are small,
    not zero). Only with those rounded to 0 (reading controller_order: rounded) are they of order {o40} and
    {o44}.
  facts:
    d40: {table: controllers, where: {quantity: eq40_mcmillan_degree, controller_order: exact}, format: ".0f"}
    d44: {table: controllers, where: {quantity: eq44_mcmillan_degree, controller_order: exact}, format: ".0f"}
    o40: {registry: eq40.order}
    o44: {registry: eq44.order}
  holds:
  - {fact: d40, op: "!=", than: o40}
  explains: [eq40.order, eq44.order]
  evidence: {anchor: "#claim-eq40.order", table: results/controllers/residues.csv}

- id: printed_arm_inconsistent
  title: The printed arm model is not a consistent Lagrangian model
  sentence: >-
    With the printed parameters the collocated τ → θ (its zeros are the ω̄ᵢ of Eqs. 35–36) has its first
    flexible pole at {p1} rad/s, below its first zero ω̄₁ = {z1} rad/s: poles and zeros do not interlace,
    which no passive collocated arm allows. The physically consistent arm (reading arm_model: consistent) has
    clamped frequencies {w1} and {w2} rad/s with two modes where Eqs. 35–36 print {z1} and {z2}.
  facts:
    p1: {table: plants/poles, where: {damping: "0"}, column: imag, reduce: min_positive, format: ".4g"}
    z1: {registry: eq35.omega1}
    z2: {registry: eq36.omega2}
    w1: {table: modal, where: {quantity: omega, index: 1, arm_model: consistent}, format: ".4g"}
    w2: {table: modal, where: {quantity: omega, index: 2, arm_model: consistent}, format: ".4g"}
  holds:
  - {fact: p1, op: "<", than: z1}
  explains: [eq35.omega1, eq36.omega2]
  evidence: {anchor: "#readings", table: results/modal/quantities.csv}
