# Smoke configuration: few readings and a coarse grid (seconds instead of a minute).
readings:
  lambdas: [printed, exact]
  normalisation: [closed_form]
  beam_data: [printed]
  payload_term: [printed]
  plant_parameters: [printed, computed]
  damping: [0.0, 0.02]
  relative_error: [elementwise]
  loop: [literal, physical, modal]
  arm_model: [printed, consistent]
  controller_order: [exact, rounded]
  n12: [eq28]
  delta_structure: [full]
  uncertainty_model: [cover, real_box]
  uncertainty_weight: [printed, ucover]
grid:
  n_points: 300
  n_dense: 6
mu_grid:
  n_points: 200
synthesis:
  max_iter: 2
  n_points: 120
  probe: 0.0            # two iterations never converge (patience 2): the probe could not decide anything
realbox:
  n_points: 30
  n_starts: 1
  search_limit: 3.0
  n_vertices: 64
  n_refine: 0
  max_boxes: 0
  exact_boxes: 0        # no Hurwitz-determinant test (some 20 s per undamped literal loop): RS at zeta = 0 stays
                        # not determinable here; zero exclusion still decides the damped loops
  exact_cells: 2000     # the damped loops here take at most 918 cells; at zeta = 0 zero exclusion cannot decide
                        # (~1e11 cells): 20000 there cost 85 s of a 130 s realbox stage for the same answer
montecarlo:
  n: 8
  chunks: 2
  seed: 2026
redesign:
  n_points: 20
  max_iter: 1
  d_order_max: 1
  n_bisect: 0
  cover_draws: 0
  montecarlo: 20
  n_steps: 501
  robstab:
    n_points: 20
    n_vertices: 16
