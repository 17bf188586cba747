# Explorer settings (--explore-config FILE of activeslam_run, activeslam_eval, activeslam_nav,
# activeslam_replay and activeslam_soak; robot.yaml's planner.explore.config). Every key is optional;
# these are the defaults. The strategy is --explore-strategy's; the robot's radius and the
# lidar's range come from the world (or robot.yaml). Unknown keys are errors. docs/exploration.md
# explains the formula.
occupied_threshold: 65     # %: a map cell at least this is an obstacle
free_threshold: 65         # %: below this (and known) is free
min_frontier_cells: 6      # smaller frontier components are dropped (0.3 m of edge at 5 cm)
keep_off_m: 0.1            # cells nearer an obstacle than the robot's radius plus this are not entered, m
costly_m: 0.15             # the band beyond that costs three times its length, m
gain_rays: 480             # rays cast from a viewpoint to count the unknown area in view
gain_weight_per_m2: 1.0    # information: utility per m^2 of unknown area in view
travel_weight_per_m: 0.5   # information: utility lost per metre of travel
uncertainty_weight: 4.0    # information: utility lost per unit of pose uncertainty u at novelty 1
pose_std_ref_m: 0.05       # u = position std / this + ess_weight * (1 - ESS / particles), m
ess_weight: 1.0
loop_threshold: 1.0        # u above this: places passed long ago are candidates (loop closures)
loop_min_path_m: 6.0       # a place is a loop closure when passed this much path ago, m
loop_gain_per_u: 3.0       # utility of a loop closure per unit of u above the threshold
history_spacing_m: 0.5     # visited places are remembered this far apart, m
keep_margin: 1.0           # information: keep the viewpoint being driven to unless another beats it by this
keep_radius_m: 1.0         # a candidate this near the current viewpoint is the same frontier, m
