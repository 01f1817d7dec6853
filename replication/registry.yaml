# Published-values registry of the paper
#   "Design and Development of a mu-Synthesis Controller for a Flexible Robotic
#    Manipulator, Modelled as a Rotating Euler-Bernoulli Beam"
#   (../shared/paper/000_7f930853d53cd0cb.txt).
#
# Every number and checkable claim the paper prints appears here once, exactly as
# printed. Nothing computed by this project is written here: replicated values come
# from the pipeline's tables (results/<stage>/quantities.csv) and statuses are
# derived by replication.compare.
#
# Format: a YAML mapping with one key, `entries`, a list of mappings with the fields
#   id          unique identifier: dotted words of letters, digits, _ ("eq31.beta1")
#   location    where the paper prints it, in the paper's own labels: "Eq. 31",
#               "Fig. 10", "Sec. 4.1", "App. C" (several separated by ", ")
#   quantity    what it is, in words
#   published   the value exactly as printed, as a string ("39.1", "-0.45",
#               "210 × 10^9", "stable"); null when the paper does not give it
#   unit        unit as printed ("mm^4", "kg/m", "rad/s", "-", "%", "s", "deg", "N m")
#   kind        value | bound | inequality | qualitative | input
#   rule        how a replicated value is compared (see replication/compare.py):
#                 digits     numeric; reproduced when equal after rounding to the
#                            printed decimals, close within the relative tolerance,
#                            discrepant otherwise
#                 category   text; reproduced when equal, contradicted otherwise
#                 holds      the claim is a statement; the replicated value is true
#                            (reproduced) or false (contradicted)
#                 at_most    replicated <= published (reproduced) or not (contradicted)
#                 below      replicated <  published (reproduced) or not (contradicted)
#                 input      a datum the project takes from the paper; not compared
#   stage       the pipeline stage that computes the replicated value; a stage that
#               does not exist yet makes the claim `pending`
#   replicated  {quantity: NAME, index: I} naming the row of the stage's quantities
#               table (index optional, e.g. the mode number)
#   tolerance   optional relative tolerance for `digits` (default from config)
#   parameters  optional, for inputs only: the printed numbers of a printed formula,
#               in the units stated, so code can build it (e.g. Eq. 38)
#   missing     for published: null, why the paper leaves it undetermined
#   note        optional free text shown in the report
#
# A second, optional top-level key, `figures`, lists the figures the project draws
# with the paper's captions (used as figure titles and in the report), each with
#   key            file stem of the drawn figure ("fig06", "fig06_envelope")
#   location       the paper's label ("Fig. 6")
#   caption        the caption exactly as printed (for a supplementary figure: ours)
#   supplementary  optional, true for a figure this project adds (no caption in the paper)
# Both lists are parsed into frozen objects and validated on load by
# replication/claims/registry.py (load_registry, load_figures).
entries:

# ---------------------------------------------------------------- Sec. 4: beam data
- id: beam.section
  location: Sec. 4
  quantity: dimensions of the steel link, length x width x thickness
  published: "1000 × 30 × 2.5"
  unit: mm^3
  kind: input
  rule: input
- id: beam.E
  location: Sec. 4
  quantity: Young's modulus of the link
  published: "210 × 10^9"
  unit: N/m^2
  kind: input
  rule: input
- id: beam.m_p
  location: Sec. 4
  quantity: payload mass at the tip
  published: "0.25"
  unit: kg
  kind: input
  rule: input
- id: beam.motor_ratio
  location: Sec. 4
  quantity: ratio J_m / (J_b n^2) ("assumed to be the unit")
  published: "1"
  unit: "-"
  kind: input
  rule: input
- id: beam.I
  location: Sec. 4
  quantity: area moment of inertia I, against b h^3 / 12 of the 30 x 2.5 mm section
  published: "39.1"
  unit: mm^4
  kind: value
  rule: digits
  stage: modal
  replicated: {quantity: I_section}
- id: beam.rho
  location: Sec. 4
  quantity: mass per unit length rho, against steel density x b x h
  published: "0.585"
  unit: kg/m
  kind: value
  rule: digits
  stage: modal
  replicated: {quantity: rho_section}
  note: The paper gives no density; the comparison uses the configured steel density.
- id: beam.J_b
  location: Sec. 4
  quantity: beam moment of inertia J_b, against rho l^3 / 3
  published: "0.195"
  unit: kg m^2
  kind: value
  rule: digits
  stage: modal
  replicated: {quantity: J_b_from_rho}
- id: beam.J_tot
  location: Sec. 4, Eq. 2
  quantity: total moment of inertia J_tot = 2 J_b
  published: "0.39"
  unit: kg m^2
  kind: value
  rule: digits
  stage: modal
  replicated: {quantity: J_tot_from_J_b}

# ------------------------------------------------- Sec. 2 and 4: eigenvalues, modes
- id: lambda.1
  location: Sec. 2, Eq. 6
  quantity: first root of the cantilever frequency equation cos(l) cosh(l) = -1
  published: "1.88"
  unit: "-"
  kind: value
  rule: digits
  stage: modal
  replicated: {quantity: lambda_root, index: 1}
- id: lambda.2
  location: Sec. 2, Eq. 6
  quantity: second root of cos(l) cosh(l) = -1
  published: "4.69"
  unit: "-"
  kind: value
  rule: digits
  stage: modal
  replicated: {quantity: lambda_root, index: 2}
- id: lambda.3
  location: Sec. 2, Eq. 6
  quantity: third root of cos(l) cosh(l) = -1
  published: "7.85"
  unit: "-"
  kind: value
  rule: digits
  stage: modal
  replicated: {quantity: lambda_root, index: 3}
- id: ratio.omega2
  location: Sec. 4
  quantity: omega_2 / omega_1 = (lambda_2 / lambda_1)^2, "about 6"
  published: "6"
  unit: "-"
  kind: value
  rule: digits
  stage: modal
  replicated: {quantity: omega_ratio, index: 2}
- id: ratio.omega3
  location: Sec. 4
  quantity: omega_3 / omega_1 = (lambda_3 / lambda_1)^2, "about 17"
  published: "17"
  unit: "-"
  kind: value
  rule: digits
  stage: modal
  replicated: {quantity: omega_ratio, index: 3}
- id: eq7.A1
  location: Eq. 7
  quantity: amplitude A_1 making int_0^l phi_1^2 dx = 1 (l = 1 m)
  published: "1"
  unit: "-"
  kind: value
  rule: digits
  stage: modal
  replicated: {quantity: A_eq7, index: 1}
- id: eq7.A2
  location: Eq. 7
  quantity: amplitude A_2 making int_0^l phi_2^2 dx = 1 (l = 1 m)
  published: "1"
  unit: "-"
  kind: value
  rule: digits
  stage: modal
  replicated: {quantity: A_eq7, index: 2}
- id: eq7.A3
  location: Eq. 7
  quantity: amplitude A_3 making int_0^l phi_3^2 dx = 1 (l = 1 m)
  published: "1"
  unit: "-"
  kind: value
  rule: digits
  stage: modal
  replicated: {quantity: A_eq7, index: 3}
- id: model.n_modes
  location: Sec. 2, Sec. 4
  quantity: number of modes kept in Eq. 18
  published: "2"
  unit: "-"
  kind: input
  rule: input

# ----------------------------------------------------- Eqs. 31-36: nominal parameters
- id: eq31.beta1
  location: Eq. 31
  quantity: nominal beta_1 (Eq. 16)
  published: "1.15"
  unit: "-"
  kind: value
  rule: digits
  stage: modal
  replicated: {quantity: beta, index: 1}
- id: eq32.beta2
  location: Eq. 32
  quantity: nominal beta_2 (Eq. 16)
  published: "2.68"
  unit: "-"
  kind: value
  rule: digits
  stage: modal
  replicated: {quantity: beta, index: 2}
- id: eq33.eta1
  location: Eq. 33
  quantity: nominal eta_1 (Eq. 17)
  published: "0.83"
  unit: "-"
  kind: value
  rule: digits
  stage: modal
  replicated: {quantity: eta, index: 1}
- id: eq34.eta2
  location: Eq. 34
  quantity: nominal eta_2 (Eq. 17)
  published: "-0.45"
  unit: "-"
  kind: value
  rule: digits
  stage: modal
  replicated: {quantity: eta, index: 2}
- id: eq35.omega1
  location: Eq. 35
  quantity: nominal omega-bar_1 = omega-tilde_1 (Eq. 10)
  published: "10.2"
  unit: rad/s
  kind: value
  rule: digits
  stage: modal
  replicated: {quantity: omega, index: 1}
- id: eq36.omega2
  location: Eq. 36
  quantity: nominal omega-bar_2 = omega-tilde_2 (Eq. 10)
  published: "104.1"
  unit: rad/s
  kind: value
  rule: digits
  stage: modal
  replicated: {quantity: omega, index: 2}

# ----------------------------------------- Sec. 4.1-4.2: uncertainty and the plant
- id: eq37.box
  location: Sec. 4.1, Eq. 37
  quantity: relative half-width of the parametric box 0.75 chi < chi < 1.25 chi
  published: "25"
  unit: "%"
  kind: input
  rule: input
- id: eq37.n_plants
  location: Sec. 4.2, Fig. 6
  quantity: number of distinct corner plants (beta_i, eta_i, omega_i at either limit)
  published: "64"
  unit: "-"
  kind: value
  rule: digits
  stage: plants
  replicated: {quantity: n_distinct_corner_plants}
- id: eq41.consistent
  location: Eq. 41, Eq. 19, Eq. 20
  quantity: G(s) of Eq. 41 is the inverse of the matrix of Eq. 18 (Eqs. 19-20)
  published: "holds"
  unit: "-"
  kind: qualitative
  rule: holds
  stage: plants
  replicated: {quantity: eq41_equals_eq18}
- id: ns.G
  location: Sec. 4.3
  quantity: the plant G(s) of Eq. 41 is stable (part of the nominal-stability argument)
  published: "stable"
  unit: "-"
  kind: qualitative
  rule: category
  stage: plants
  replicated: {quantity: G_stability}
- id: fig6.coincide
  location: Fig. 6, Sec. 4.2
  quantity: some of the 64 relative-error curves coincide (fewer than 64 distinct curves)
  published: "holds"
  unit: "-"
  kind: qualitative
  rule: holds
  stage: uncertainty
  replicated: {quantity: some_curves_coincide}
- id: eq38.W_m
  location: Eq. 38
  quantity: multiplicative input uncertainty weight
  published: "0.25 ((s + 1000)/(s + 50))^2"
  unit: "-"
  kind: input
  rule: input
  parameters: {gain: 0.25, zero: 1000, pole: 50, power: 2}
- id: eq38.bounds
  location: Eq. 38, Fig. 6
  quantity: "|W_m(j omega)| >= l_1(omega), the largest relative error of the 64 plants, at every frequency"
  published: "holds"
  unit: "-"
  kind: inequality
  rule: holds
  stage: uncertainty
  replicated: {quantity: W_m_bounds_all}
- id: eq39.W_p
  location: Eq. 39
  quantity: performance weight (M = 1.1, omega_B* = 1.82 rad/s, A = 2e-4 / 1.82)
  published: "(s/1.1 + 1.82)/(s + 2 × 10^-4)"
  unit: "-"
  kind: input
  rule: input
  parameters: {num_s: 0.9090909090909091, num_0: 1.82, den_0: 0.0002, M: 1.1, omega_b: 1.82}
- id: w_u.weight
  location: Sec. 3, Eq. 28
  quantity: control-effort weight W_u
  published: null
  missing: The paper uses W_u in N (Eq. 28) but never gives it; the project's value is a config choice.
  unit: "-"
  kind: value
  rule: digits
  stage: uncertainty
  replicated: {quantity: W_u_gain}

# ------------------------------------------------------------- Eq. 39: the spec
- id: spec.overshoot
  location: Sec. 4.2, Eq. 39, Fig. 11
  quantity: maximum overshoot of the angle step response (nominal plant)
  published: "10"
  unit: "%"
  kind: bound
  rule: at_most
  stage: timeresp
  replicated: {quantity: overshoot_nominal}
- id: spec.rise_time
  location: Sec. 4.2, Eq. 39, Fig. 11
  quantity: rise time of the angle step response, "about 1.5 s" (nominal plant)
  published: "1.5"
  unit: s
  kind: value
  rule: digits
  tolerance: 0.2
  stage: timeresp
  replicated: {quantity: rise_time_nominal}
- id: spec.ss_error
  location: Sec. 4.2, Eq. 39, Fig. 11
  quantity: steady-state tracking error of the angle (error ~ 0)
  published: "0"
  unit: deg
  kind: value
  rule: digits
  stage: timeresp
  replicated: {quantity: ss_error_nominal}

# ------------------------------------------------------- Sec. 4.3: controllers
- id: dk.order
  location: Sec. 4.3
  quantity: order of the DK-iteration mu-synthesis controller
  published: "16"
  unit: "-"
  kind: value
  rule: digits
  stage: synthesis
  replicated: {quantity: k_order}
- id: eq40.K
  location: Eq. 40
  quantity: reduced controller K
  published: "1/((s + 0.005)(s + 0.14)) [[s + 0.24, s + 0.25], [s + 0.51, s + 0.59]]"
  unit: "-"
  kind: input
  rule: input
  parameters: {poles: [-0.005, -0.14], zeros: [[-0.24, -0.25], [-0.51, -0.59]]}
- id: eq40.order
  location: Sec. 4.3, Eq. 40
  quantity: order of the reduced controller of Eq. 40 ("a second order controller")
  published: "2"
  unit: "-"
  kind: value
  rule: digits
  stage: controllers
  replicated: {quantity: eq40_mcmillan_degree}
- id: eq40.stable
  location: Sec. 4.3
  quantity: the controller of Eq. 40 is stable
  published: "stable"
  unit: "-"
  kind: qualitative
  rule: category
  stage: controllers
  replicated: {quantity: eq40_stability}
- id: fig7.unstable
  location: Fig. 7, Sec. 4.3
  quantity: Eq. 40 on the perturbed plant (beta = 1.2 beta-bar, eta = 0.8 eta-bar, omega = omega-bar) gives an unstable closed loop
  published: "unstable"
  unit: "-"
  kind: qualitative
  rule: category
  stage: stability
  replicated: {quantity: eq40_perturbed_stability}
- id: fig7.perturbed_plant
  location: Sec. 4.3, Fig. 7, Fig. 11
  quantity: the perturbed plant used for Figs. 7, 11, 12, 14
  published: "β_i = 1.2β̄_i, η_i = 0.8η̄_i, ω_i = ω̄_i"
  unit: "-"
  kind: input
  rule: input
  parameters: {beta: 1.2, eta: 0.8, omega: 1.0}
- id: fig8.KG_unstable
  location: Fig. 8, Eqs. 42-43
  quantity: the root loci of K_11 G*_11 and K_22 G*_22 have closed-loop poles with positive real parts ([KG*] unstable)
  published: "unstable"
  unit: "-"
  kind: qualitative
  rule: category
  stage: rootlocus
  replicated: {quantity: eq40_rootlocus_stability}
- id: fig8.similar
  location: Fig. 8
  quantity: the root loci of K_21 G*_21 and K_12 G*_12 are similar to those of K_11 G*_11 and K_22 G*_22
  published: "holds"
  unit: "-"
  kind: qualitative
  rule: holds
  stage: rootlocus
  replicated: {quantity: eq40_offdiagonal_loci_similar}
- id: eq44.K_hat
  location: Eq. 44
  quantity: modified controller K-hat
  published: "1/((s + 0.005)(s + 0.14)(s + 10)) [[(s + 0.24)(s^2 + 16), (s + 0.25)(s^2 + 1200)], [(s + 0.51)(s^2 + 16), (s + 0.59)(s^2 + 1200)]]"
  unit: "-"
  kind: input
  rule: input
  parameters: {poles: [-0.005, -0.14, -10], zeros: [[-0.24, -0.25], [-0.51, -0.59]], notch: [16, 1200]}
- id: eq44.order
  location: Sec. 4.3, Eq. 44
  quantity: order of the modified controller of Eq. 44 ("a third-order controller")
  published: "3"
  unit: "-"
  kind: value
  rule: digits
  stage: controllers
  replicated: {quantity: eq44_mcmillan_degree}
- id: fig9.stable
  location: Fig. 9
  quantity: the root loci of K-hat_11 G*_11 and K-hat_22 G*_22 are stable
  published: "stable"
  unit: "-"
  kind: qualitative
  rule: category
  stage: rootlocus
  replicated: {quantity: eq44_rootlocus_stability}

# ---------------------------------------------- Sec. 4.3: nominal stability list
- id: ns.K_hat
  location: Sec. 4.3
  quantity: K-hat(s) of Eq. 44 is stable
  published: "stable"
  unit: "-"
  kind: qualitative
  rule: category
  stage: stability
  replicated: {quantity: K_hat_stability}
- id: ns.K_hat_G
  location: Sec. 4.3
  quantity: K-hat(s) G(s) is stable
  published: "stable"
  unit: "-"
  kind: qualitative
  rule: category
  stage: stability
  replicated: {quantity: K_hat_G_stability}
- id: ns.S
  location: Sec. 4.3, Eq. 30
  quantity: S(s) = (I + G K-hat)^-1 is stable
  published: "stable"
  unit: "-"
  kind: qualitative
  rule: category
  stage: stability
  replicated: {quantity: S_stability}
- id: ns.SG
  location: Sec. 4.3
  quantity: S(s) G(s) is stable
  published: "stable"
  unit: "-"
  kind: qualitative
  rule: category
  stage: stability
  replicated: {quantity: SG_stability}
- id: ns.K_hat_S
  location: Sec. 4.3
  quantity: K-hat(s) S(s) is stable
  published: "stable"
  unit: "-"
  kind: qualitative
  rule: category
  stage: stability
  replicated: {quantity: K_hat_S_stability}
- id: ns.T
  location: Sec. 4.3
  quantity: T(s) = G K-hat (I + G K-hat)^-1 is stable
  published: "stable"
  unit: "-"
  kind: qualitative
  rule: category
  stage: stability
  replicated: {quantity: T_stability}

# ------------------------------------------------------------ Fig. 10, Fig. 13: mu
- id: fig10.NP
  location: Fig. 10, Eq. 24
  quantity: "nominal performance: peak over omega of sigma-bar(N_22) = |W_p S| < 1"
  published: "1"
  unit: "-"
  kind: inequality
  rule: below
  stage: mu
  replicated: {quantity: np_peak}
- id: fig10.RS
  location: Fig. 10, Eq. 25
  quantity: "robust stability: peak over omega of mu_Delta(N_11) < 1"
  published: "1"
  unit: "-"
  kind: inequality
  rule: below
  stage: mu
  replicated: {quantity: rs_peak}
- id: fig10.RP
  location: Fig. 10, Eq. 26
  quantity: "robust performance: peak over omega of mu_Delta-hat(N) < 1"
  published: "1"
  unit: "-"
  kind: inequality
  rule: below
  stage: mu
  replicated: {quantity: rp_peak}
- id: fig10.WmT
  location: Fig. 10, Sec. 4.3
  quantity: "||W_m T||_inf with the modified controller"
  published: "0.2"
  unit: "-"
  kind: value
  rule: digits
  stage: mu
  replicated: {quantity: wmt_peak}
- id: fig10.margin
  location: Sec. 4.3
  quantity: "factor by which the uncertainty may grow before instability (printed as 1 / ||W_m T||_inf = 1/0.2); computed as 1 / mu_Delta(N_11), the RS quantity of Eq. 25"
  published: "5"
  unit: "-"
  kind: value
  rule: digits
  stage: mu
  replicated: {quantity: rs_margin}
- id: fig10.all
  location: Fig. 10, Sec. 4.3
  quantity: "all robust stability, nominal performance, and robust performance are achieved (NP, RS, RP < 1 and NS)"
  published: "holds"
  unit: "-"
  kind: qualitative
  rule: holds
  stage: mu
  replicated: {quantity: all_achieved}
- id: fig10.weights_compatible
  location: Sec. 4.3, Eq. 38, Eq. 39
  quantity: "the printed weights allow ||W_p S||_inf <= 1 and ||W_m T||_inf <= 1 together (implied by NP and RS being achieved)"
  published: "holds"
  unit: "-"
  kind: qualitative
  rule: holds
  stage: mu
  replicated: {quantity: np_rs_jointly_possible}
- id: fig13.KS
  location: Fig. 13, Sec. 4.3
  quantity: "||K-hat S||_inf <= 1 (no saturation of the torque)"
  published: "1"
  unit: "-"
  kind: bound
  rule: at_most
  stage: mu
  replicated: {quantity: ks_peak}

# ----------------------------------------------------- Figs. 11-15: time responses
- id: fig11.step_input
  location: Sec. 4.3, Fig. 11
  quantity: commanded rotation, theta_0 = 0 to theta_d
  published: "35"
  unit: deg
  kind: input
  rule: input
- id: fig11.nominal_spec
  location: Fig. 11
  quantity: the angle response of the nominal plant meets the Eq. 39 spec
  published: "holds"
  unit: "-"
  kind: qualitative
  rule: holds
  stage: timeresp
  replicated: {quantity: spec_met_nominal}
- id: fig11.perturbed_spec
  location: Fig. 11
  quantity: the angle response of the perturbed plant meets the Eq. 39 spec
  published: "holds"
  unit: "-"
  kind: qualitative
  rule: holds
  stage: timeresp
  replicated: {quantity: spec_met_perturbed}
- id: fig12.suppressed
  location: Fig. 12
  quantity: the tip vibration is suppressed (decays to zero) with the modified controller
  published: "holds"
  unit: "-"
  kind: qualitative
  rule: holds
  stage: timeresp
  replicated: {quantity: tip_vibration_suppressed}
- id: fig12.perturbed_larger
  location: Fig. 12
  quantity: the perturbed plant oscillates with larger tip amplitudes than the nominal one
  published: "holds"
  unit: "-"
  kind: qualitative
  rule: holds
  stage: timeresp
  replicated: {quantity: tip_perturbed_larger}
- id: fig14.more_torque
  location: Fig. 14, Sec. 5
  quantity: the perturbed plant needs more motor torque than the nominal one
  published: "holds"
  unit: "-"
  kind: qualitative
  rule: holds
  stage: timeresp
  replicated: {quantity: torque_perturbed_larger}
- id: sec4.higher_modes
  location: Sec. 4
  quantity: modes 3 and higher have a negligible effect on the time responses
  published: "holds"
  unit: "-"
  kind: qualitative
  rule: holds
  stage: timeresp
  replicated: {quantity: higher_modes_negligible}
- id: fig15.reduction
  location: Fig. 15, App. B
  quantity: the second-order controller approximates the 16th-order one accurately
  published: "holds"
  unit: "-"
  kind: qualitative
  rule: holds
  stage: synthesis
  replicated: {quantity: reduction_accurate}
  note: The paper's 16th-order controller is not printed; the claim is tested on this project's own mu-synthesis controller.

# --------------------------------------------------------------- App. C: PID
- id: pid.gains
  location: App. C
  quantity: gains of the PID controller compared in Figs. 16-18
  published: null
  missing: '"Due to the well-known design of PID controller, its formulation is not presented."'
  unit: "-"
  kind: value
  rule: digits
  stage: pid
  replicated: {quantity: pid_kp}
- id: appc.angle_oscillatory
  location: App. C, Fig. 16
  quantity: with the PID the angle response is more oscillatory than with the robust controller
  published: "holds"
  unit: "-"
  kind: qualitative
  rule: holds
  stage: pid
  replicated: {quantity: pid_angle_more_oscillatory}
- id: appc.tip_oscillatory
  location: App. C, Fig. 17
  quantity: with the PID the tip deflection is more oscillatory than with the robust controller
  published: "holds"
  unit: "-"
  kind: qualitative
  rule: holds
  stage: pid
  replicated: {quantity: pid_tip_more_oscillatory}
- id: appc.ss_error
  location: App. C, Figs. 16-17
  quantity: the PID responses have a steady-state error
  published: "holds"
  unit: "-"
  kind: qualitative
  rule: holds
  stage: pid
  replicated: {quantity: pid_has_ss_error}
- id: appc.more_torque
  location: App. C, Fig. 18
  quantity: the PID needs more motor torque than the robust controller
  published: "holds"
  unit: "-"
  kind: qualitative
  rule: holds
  stage: pid
  replicated: {quantity: pid_more_torque}

# ---------------------------------------------------------------- figures: the paper's captions
figures:
- key: fig06
  location: Fig. 6
  caption: "Figure 6. Relative errors |(G_p - G)/G| for 2^6 perturbed plants."
- key: fig06_envelope
  location: Fig. 6
  caption: "Figure 6 (envelope). l_1(omega) under each damping and relative-error reading, against |W_m| of Eq. 38."
  supplementary: true
- key: fig07
  location: Fig. 7
  caption: "Figure 7. Manipulator tip deflection after applying the robust controller designed in the first stage."
- key: fig08
  location: Fig. 8
  caption: "Figure 8. The root locus of the transfer functions (a) K11 G*11 (or K21 G*21) and (b) K22 G*22 (or K12 G*12)."
- key: fig09
  location: Fig. 9
  caption: "Figure 9. The root locus of the transfer functions (a) K-hat11 G*11 (or K-hat21 G*21) and (b) K-hat22 G*22 (or K-hat12 G*12)."
- key: fig10
  location: Fig. 10
  caption: "Figure 10. mu-plots of nominal performance (NP: dashed line), robust stability (RS: dots) and robust performance (RP: solid line) for the manipulator system with modified optimal robust controller."
- key: fig11
  location: Fig. 11
  caption: "Figure 11. Rotational angle response to the desired value theta_d = 35 deg for the nominal (solid line) and uncertain (dashed line) plants."
- key: fig12
  location: Fig. 12
  caption: "Figure 12. Manipulator tip deflection after applying the optimal robust controller for nominal (circles) and uncertain plants (solid line)."
- key: fig13
  location: Fig. 13
  caption: "Figure 13. mu-plots for the transfer function K-hat S with the modified optimal robust controller."
- key: fig14
  location: Fig. 14
  caption: "Figure 14. Required motor torque for the nominal (circles) and uncertain (solid line) plants."
- key: fig15
  location: Fig. 15
  caption: "Figure 15. Bode diagrams of K11 (a), K12 (b), K21 (c), and K22 (d) of the 16-order (solid line) and reduced second order (dashed line) robust controllers."
- key: fig16
  location: Fig. 16
  caption: "Figure 16. Rotational angle response to the desired value theta_d = 35 deg for the nominal model after implementation of the optimal robust controller (solid line) and a classical PID controller (dashed line)."
- key: fig17
  location: Fig. 17
  caption: "Figure 17. Manipulator tip deflection for the nominal model after implementation of the optimal robust controller (solid line) and a classical PID controller (dashed line)."
- key: fig18
  location: Fig. 18
  caption: "Figure 18. Required motor torque for the nominal model after implementation of the optimal robust controller (solid line) and a classical PID controller (dashed line)."
- key: fig11_redesign
  location: Fig. 11
  caption: "Figure 11 (redesign). Not in the paper: the redesign on the consistent arm, the counterpart of Figs. 10, 11, 12 and 14: mu of each DK design over frequency (RP, NP, RS; real parameters covered by complex blocks) and the 35 deg step of the nominal and the worst corner three-mode arm."
  supplementary: true
