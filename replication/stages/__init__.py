"""Pipeline stages: each ``compute(...)`` returns the tables of one stage.

Stages do no file I/O; the workflow scripts read their inputs and write the
returned tables. Every stage writes a long ``quantities`` table with the columns
of :data:`replication.tables.QUANTITY_COLUMNS`, which the claims stage reads.
"""

#: Stages that exist. A registry entry naming another stage is `pending`.
AVAILABLE = ("modal", "plants", "uncertainty", "controllers", "stability", "rootlocus", "mu",
             "timeresp", "pid", "synthesis", "realbox")

#: Stages whose rows evaluate claims of other stages under another reading: ``realbox`` computes
#: RS, RP, the margin (``mu``) and Fig. 7's claim (``stability``) under ``uncertainty_model: real_box``.
EXTENDS = {"realbox": ("mu", "stability")}

#: The quantities each stage writes to its ``quantities`` table: the names registry entries may
#: reference (``replicated.quantity``), checked by ``replicate`` before anything runs and, against
#: the tables a run really writes, by the tests.
QUANTITIES = {
    "modal": frozenset({"A_eq7", "I_section", "J_b_from_rho", "J_tot_from_J_b", "beta", "eta", "lambda_root",
                        "omega", "omega_ratio", "rho_section"}),
    "plants": frozenset({"G_stability", "eq41_equals_eq18", "n_distinct_corner_plants"}),
    "uncertainty": frozenset({"W_m_bounds_all", "W_u_gain", "max_ratio_l1_W_m", "some_curves_coincide"}),
    "controllers": frozenset({"eq40_mcmillan_degree", "eq40_stability", "eq44_mcmillan_degree", "eq44_stability"}),
    "stability": frozenset({"K_hat_G_stability", "K_hat_S_stability", "K_hat_stability", "SG_stability",
                            "S_stability", "T_stability", "eq40_nominal_stability", "eq40_perturbed_stability"}),
    "rootlocus": frozenset({"eq40_offdiagonal_loci_similar", "eq40_rootlocus_stability", "eq44_rootlocus_stability"}),
    "mu": frozenset({"all_achieved", "ks_peak", "np_peak", "np_rs_jointly_possible", "rp_peak", "rs_margin",
                     "rs_peak", "weight_limit_at_0", "wm_at_0", "wmt_peak", "wp_at_0"}),
    "timeresp": frozenset({"higher_modes_negligible", "overshoot_nominal", "peak_torque_nominal", "rise_time_nominal",
                           "settling_time_nominal", "spec_met_nominal", "spec_met_perturbed", "ss_error_nominal",
                           "tip_perturbed_larger", "tip_vibration_suppressed", "torque_perturbed_larger"}),
    "pid": frozenset({"pid_angle_more_oscillatory", "pid_has_ss_error", "pid_kp", "pid_more_torque",
                      "pid_tip_more_oscillatory"}),
    "realbox": frozenset({"all_achieved", "eq40_perturbed_stability", "rp_peak", "rs_margin", "rs_peak"}),
    "synthesis": frozenset({"k_order", "reduced_vs_eq40", "reduction_accurate", "synthesis_peak_mu",
                            "ucover_over_eq38_max"}),
}
