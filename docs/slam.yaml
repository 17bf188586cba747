# FastSLAM settings (activeslam_run/activeslam_nav/activeslam_replay/activeslam_rawlog
# --slam-config FILE). Every key is optional; these are the defaults, tuned for the simulated
# Turtlebot2 (dt 0.2 s, 360-beam lidar, 6-7 m rooms). Unknown keys are errors.
particles: 30                  # particles (MRPT's own default is 1)
algorithm: optimal             # optimal (pfOptimalProposal) | standard | auxiliary
resampling: systematic         # multinomial | residual | stratified | systematic
resample_ess: 0.5              # resample when ESS / particles falls below this
resolution_m: 0.05             # grid cell, m
localize_lin_m: 0.2            # run the filter after this much travel, m ...
localize_ang_rad: 0.17         # ... or this much turning, rad
insert_lin_m: 0.3              # insert the scan into the maps after this much travel, m ...
insert_ang_rad: 0.35           # ... or this much turning, rad
icp_max_iterations: 40         # scan matching of the optimal proposal
icp_threshold_dist_m: 0.3      # initial correspondence distance, m (MRPT: 0.75; the search
                               # window it sets is where the time goes)
icp_threshold_ang_rad: 0.0026  # its growth with range, rad
icp_smallest_threshold_dist_m: 0.1
icp_decimation: 5              # use every n-th point for correspondences
icp_skip_covariance: false
icp_refine_iterations: 10      # refine ICP's pose on the interpolated grid, every icp_decimation-th point (0: off)
proposal: scan                 # scan (the scan's geometry times the motion model) | icp (MRPT's)
lf_std_hit_m: 0.05             # likelihood field: std of a hit, m
lf_max_corr_m: 0.3             # farthest correspondence, m
lf_decimation: 4               # use every n-th beam
lf_z_hit: 0.95
lf_z_random: 0.05
max_occupancy_certainty: 0.65  # occupancy update per hit (0.5..1)
max_insert_distance_m: 12.0    # returns farther than this are not inserted (set from the lidar)
motion_xy_per_m: 0.15          # odometry model: std of x, y per metre, m/m
motion_phi_per_m_rad: 0.1      # std of yaw per metre, rad/m
motion_phi_per_rad: 0.1        # std of yaw per radian turned
motion_min_xy_m: 0.005
motion_min_phi_rad: 0.005
min_valid_fraction: 0.1        # scans with fewer valid beams (overall, or among those the
                               # likelihood reads) are not used
max_step_translation_m: 0.5    # a larger odometry step between two scans is a jump: ignored
max_step_rotation_rad: 1.5
noise_from_scans: true         # raise lf_std_hit_m, lf_max_corr_m, icp_smallest_threshold_dist_m
                               # to 1, 4 and 2 x the range noise measured on the scans (median
                               # over the first 200 usable scans), never lower them
gate_sigmas: 5.0               # motion gate: a scan-matched pose may differ from the odometry
gate_min_xy_m: 0.5             # prediction by gate_min + gate_sigmas x the motion model's std;
gate_min_phi_rad: 0.3          # beyond, the particle keeps the prediction (gate_sigmas 0: off)
max_map_side_m: 400.0          # a grid never grows past this, m
fit_distance_m: 0.1            # a beam fits when it ends this close to an occupied cell (at
                               # least 2 cells and 2 x lf_std_hit_m); beams into unknown space
                               # do not count
divergence_fit: 0.8            # a filter update whose fitting share is below this is bad, and
                               # its scan is not inserted into the maps
divergence_updates: 10         # this many bad updates in a row: diverged (metrics, EVENT)
