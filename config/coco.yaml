# CoCo-TAMP runtime configuration: one section per module. Every key is optional; the
# defaults (in each module's config struct, with units) are what is written here.
# Unknown keys are errors. Units are in the key names (_m, _s, _deg, _rad, _mps).
seed: 1

camera:
  hfov_deg: 58.0      # HSR head Xtion horizontal field of view
  vfov_deg: 45.0
  min_range_m: 0.8
  max_range_m: 3.5
  min_height_m: 1.0    # optical centre, torso down [m]
  max_height_m: 1.35   # torso fully lifted (HSR arm_lift_joint raises the head by half) [m]
  forward_m: 0.05

robot:
  base_radius_m: 0.22
  reach_m: 0.9                  # max horizontal grasp/place reach from the base centre [m]
  min_reach_m: 0.25             # min horizontal reach [m]
  pan_min_rad: -3.84            # head_pan_joint limits [rad] (HSR)
  pan_max_rad: 1.75
  tilt_min_rad: -1.57           # head_tilt_joint limits [rad]
  tilt_max_rad: 0.52
  arm_max_height_m: 1.35        # highest surface top the gripper reaches [m]
  drive_over_height_m: 0.03     # boxes this low (carpets) are driven over, not around [m]

llm:
  # Servers (OpenAI HTTP API). Defaults: modules/llm/model_servers/run_model_servers.sh on loopback.
  # For a hosted model (e.g. GPT-4o) see docs/llm.md: set the URL, model, api_key_env and
  # prior_mode: mcqa.
  completions_base_url: "http://127.0.0.1:18081/v1"   # /completions, /chat/completions
  embeddings_base_url: "http://127.0.0.1:18082/v1"    # /embeddings
  model: "gemma-3-270m-q4_k_m"
  embedding_model: "all-MiniLM-L6-v2"
  api_key_env: ""              # NAME of the env var holding the key ("" = none); never the key
  connect_timeout_s: 2.0
  request_timeout_s: 60.0
  max_retries: 3               # extra attempts on HTTP 429/5xx and on connect failures
  backoff_initial_s: 0.25      # doubled per retry, jittered (seeded); Retry-After honoured
  backoff_max_s: 8.0
  max_concurrency: 2           # HTTP requests in flight
  max_reply_bytes: 4194304    # [bytes] a longer reply is refused as it arrives (a hostile server)
  seed: 1
  # Priors (Sec. III-A): cloze scoring for small local models, mcqa (lettered) for GPT-4o;
  # how the answer becomes the prior: section prior: below.
  prior_examples: 4            # few-shot: train objects with their human-preferred place
  prior_data_csv: ../shared/housekeep/housekeep_rankings.csv   # base rate + examples
  prior_data_splits: ../shared/housekeep/splits.yaml
  prior_data_split: train      # only train objects' annotations reach the prior
  prior_data_normalisation: positive
  prior_data_file: ""          # derived data (coco_prior_data) read instead of the annotations ("" = the CSV)
  prior_mode: cloze            # cloze | mcqa | embedding
  embedding_temperature: 0.05  # softmax temperature on cosines (prior_mode embedding)
  mcqa_orders: 4               # cyclic option orders averaged
  mcqa_top_logprobs: 20
  mcqa_endpoint: chat          # chat | completions
  letter_token_ids: []         # token ids of "A","B",... for logit_bias (model-specific)
  logit_bias: 100.0
  prob_floor: 0.01
  cloze_logprobs: 500          # top-N first tokens in one request
  cloze_max_tokens: 1          # option tokens scored
  cloze_room_template: "In a house, {a_object} is usually found in the"
  cloze_surface_template: "In {a_room}, {a_object} is usually found on the"
  cloze_null_object: "thing"
  cloze_calibrate: false       # content-free calibration (off: it hurt with examples)
  cloze_temperature: 8.0      # softmax temperature on cloze scores (fitted, docs/llm.md)
  # Co-location model (Sec. III-B, Appendix A).
  similarity_source: name      # description (paper; for hosted models) | name (docs/llm.md)
  description_max_tokens: 120
  # Toggler (Appendix B): list, because the small model is at chance (docs/llm.md).
  toggle_mode: list            # llm | list
  toggle_top_logprobs: 500     # True/False are far down the list of small models (OpenAI: <= 20)
  toggle_spread_classes: [light_switch, doorknob, door_handle, power_outlet, smoke_detector,
    light_bulb, lamp, trash_can, wastebasket, tissue_box, clock, picture_frame, cushion, candle,
    plant, houseplant, rug, curtain, towel, battery, remote_control, charger, phone, book, cup,
    mug, water_bottle, shoe, coat_hanger, mirror]
  # LGBU (Appendix C): the context prompt, answered like the priors (cloze here, mcqa: GPT-4o).
  lgbu_mode: cloze             # cloze | mcqa
  lgbu_orders: 1               # cyclic option orders averaged (lgbu_mode mcqa)
  cache_path: "build/llm_cache.sqlite"   # SQLite response cache ("" = off)
  cache_retry_s: 30.0          # coco_llm_gateway: a cache it cannot open (full disk) is tried again this often [s]
  node_workers: 1
  heartbeat_period_s: 1.0

estimator:
  method: mcqa_comodel          # baseline | comodel | lgbu | mcqa | mcqa_comodel | mcqa_lgbu | oracle | human_prior
  p_fn: 0.01                    # detector false-negative rate (Sec. III-B)
  p_fp: 0.01                    # detector false-positive rate
  room_visibility: belief_weighted  # v_r of eq. 3: mean (n_{s,0} = N on every surface, the paper's
                                # formula as written) | belief_weighted (sum bel(s|r) v_s)
  similarity_transform: affine_clamp   # identity | affine_clamp: clamp(a (sim - b), -c, c) |
                                # calibrated: the fitted map below (docs/estimator.md)
  colocation_map: config/colocation/housekeep_name.yaml  # calibrated: raw sim -> sim' (fitted)
  sim_scale: 2.0                # a
  sim_offset: 0.20              # b: mean MiniLM cosine of Housekeep pairs (docs/estimator.md)
  sim_clamp: 0.9                # c
  same_class_sim: 0.95          # two instances of one class
  toggle_threshold: 0.5         # P(spread through house) above this: no co-location for the class
  num_particles: 1000           # N per (task object, surface)
  particle_height_m: 0.04       # particles sit this far above the surface top [m]
  measurement_sigma_m: 0.05     # Gaussian detection model sigma, eq. 13 [m]
  colocation_lambda_m: 0.5      # lambda of eq. 15 [m]
  jitter_sigma_m: [0.05, 0.05, 0.0]   # resampling jitter x, y, z [m]
  lgbu_floor: 0.01              # floor on LGBU answers before normalising
  prior_floor: 0.01             # floor on MCQA priors before normalising
  human_prior_colocation: false # human_prior method with the co-location model
  colocation_once_per_object: true   # co-location evidence once per object placement
  summary_particles: 64         # particles per surface in the exported belief
  detected_object_half_m: 0.04  # half extent of a detected object's occluder box [m]
  seed: 0                       # 0 = derive from the top-level seed
  node_resend_period_s: 1.0     # coco_estimator: re-ask unanswered LLM queries [s] (the gateway queues a request once)
  node_publish_period_s: 1.0    # coco_estimator: re-publish the belief [s]
  node_memory_period_s: 2.0     # coco_estimator: publish the household memory (COCO_MEMORY) [s]
  memory:                       # the household memory: what earlier tasks saw (docs/estimator.md)
    enabled: true               # a robot lives in one home; false: every task from its prior
    cell_m: 0.25                # memory cells on surface tops, at most this side [m]
    max_cells_per_surface: 32
    max_entries: 1024           # beyond: the oldest is folded into the next look at its surface
    move_rate_prior_per_h: 0.1  # prior median of how often people move an object [1/h] ...
    move_rate_prior_log10_sd: 1.0   # ... and its spread (log10); learned from surprises
    move_rate_min_per_h: 0.0001 # the grid the rate is learned on [1/h]
    move_rate_max_per_h: 100.0
    move_rate_grid: 61          # 10 points a decade (the 5-95 % interval is read on it)
    coverage_full: 0.6          # a cell seen this well (share of its points) is a full look: an object shows from part of it
    occluder_min_p_there: 0.5   # what earlier tasks saw occludes from a task's start while P(still there) >= this

executor:
  replan_limit: 100             # the episode fails after this many replans (the paper: 100)
  no_plan_limit: 5              # ... or after this many planner failures in a row ("stuck")
  plan_budget_s: 5.0            # planner wall-time budget per call [s]
  plan_timeout_s: 15.0          # no plan yet: ask again after this wall time (3 x plan_budget_s) [s]
  plan_resend_s: 1.5            # no plan yet: send the same request again this often [s]
  action_resend_s: 1.5          # no status yet: re-send the command id this often [s]
  action_timeout_s: 10.0        # RUNNING came, no final status: re-send this often [s]
  belief_resend_s: 2.0          # after a detect, no belief with it: re-send the detect (the look is replayed) [s]
  belief_timeout_s: 20.0        # after a detect, wait at most this for the belief [s]
  seed: 1                       # base seed of plan requests (seed + plan index)

sim:
  time:                         # HSR-like time model (docs/simulator.md)
    base_speed_mps: 0.3         # base translation [m/s]
    turn_rate_radps: 0.5        # base rotation [rad/s]
    head_speed_radps: 1.0       # head pan/tilt joints [rad/s]
    lift_speed_mps: 0.1         # camera height change by the torso lift [m/s]
    detect_dwell_s: 2.0         # capture + detector per detect [s]
    pick_s: 8.0                 # one grasp [s]
    place_s: 8.0                # one placement [s]
  detect_min_visible_fraction: 0.3  # share of an object's sample points that must be visible
  findable_min_visible_fraction: 0.7  # coco_bench living runs: a target less visible from its best view is put down again
  detect_pose_sigma_m: 0.01     # Gaussian noise on detected positions [m]
  p_false_negative: 0.0         # per visible object per detect (0: deterministic demo)
  p_false_positive: 0.0         # one spurious detection per detect
  path_step_m: 0.05             # move_base collision-check spacing [m]
  path_start_tolerance_m: 0.1   # path[0] must be this close to the base [m]
  place_height_tolerance_m: 0.15  # |place target z - surface top| [m]
  robot_state_period_s: 0.1     # coco_sim: COCO_ROBOT_STATE period [s]
  world_period_s: 1.0           # coco_sim: COCO_WORLD period [s]
  realtime_factor: 0.0          # coco_sim: wall s per simulated s before a result (0 = instant)

generator:
  housekeep_csv: ../shared/housekeep/housekeep_rankings.csv  # relative to the working dir
  splits_yaml: ../shared/housekeep/splits.yaml               # Housekeep object splits
  normalisation: positive       # max(S, 0) / (10N); absolute (S + 10N) / (20N); room_minmax; share
  incorrect_rank1: least_likely # CSV incorrect rank 1 = least likely (the paper's reading)
  mode: paper                   # paper: objects per surface from P(object | room, surface);
                                # per_object: one of each object_classes from P(surface | object)
  objects_per_surface: 3        # paper: distinct classes drawn per surface
  target_split: test            # paper: task object from this split (train | val | test | all)
  object_split: all             # the other objects placed in the household from this split
  object_classes: [apple, banana, orange, lemon, peach, mug, bowl, book, cracker_box, flat_screwdriver, hammer, toothbrush_holder]
  target: ""                    # task object ("" = drawn; paper: a target-split class placed once)
  obstacles_per_surface: 1      # thin occluders on each surface top
  obstacle_height_m: 0.25
  obstacle_thickness_m: 0.04
  obstacle_length_frac: 0.5     # occluder length / surface edge length
  room_size_m: 5.0              # square rooms [m]
  grid_columns: 2
  doorway_m: 1.0
  wall_thickness_m: 0.1
  wall_height_m: 2.0
  wall_gap_m: 0.1               # surface back to wall [m]
  object_size_m: 0.08           # object cube side [m]
  object_reach_depth_m: 0.5     # objects within this of the surface front edge (arm reach) [m]

render:
  pixels_per_m: 100.0
  margin_px: 30
  draw_objects: true            # ground truth: debugging / simulator views only
  draw_labels: true
  draw_frustum: true
  font_scale: 0.4

planner:
  domain_file: config/pddl/domain.pddl   # relative to the working directory
  stream_file: config/pddl/stream.pddl
  heuristic: hff                # hff, hadd, hmax or blind (hmax: optimal A*, docs/planner.md)
  search_weight: 1.0            # weighted A*: f = g + w h (< 0: greedy best-first)
  default_time_budget_s: 10.0   # when a request gives none (SS-Replan: 10 s per call)
  vis_min_dist_m: 0.5           # inverse-visibility ring around the belief pose
  vis_max_dist_m: 1.5
  vis_attempts: 500             # base samples per inverse-visibility call
  view_heights: 3               # camera heights tried per view, min..max (1 = always min)
  view_height_min_gain: 0.1     # raise the head only if it sees this much more belief [0-1]
  ik_attempts: 300              # base samples per inverse-kinematics call
  place_inset_m: 0.08           # place points stay this far inside the top face
  place_max_samples: 10         # place points per (object, surface)
  clearance_m: 0.03             # extra base radius kept from geometry when planning
  collision_step_m: 0.02        # collision-check spacing along base paths
  robot_height_m: 1.0           # base collision cylinder height
  motion_planner: rrtconnect    # rrtconnect or prm
  motion_time_s: 0.5            # OMPL limit per base motion
  ompl_seed: 1                  # OMPL global seed (per-query samplers are seeded from the request)
  max_optimistic_level: 3       # stream instance depth bound
  stream_max_failures: 2        # empty calls before a stream instance is given up
  stream_max_fruitless: 8       # samples that fed a failed stream call before a sampler is
                                # retired; 0 = never (docs/planner.md)
  max_iterations: 60            # focused-solver iterations per solve
  cost_slack: 0.0               # accept a plan within (1 + slack) x the optimistic bound
  geodesic_cell_m: 0.25         # grid of the MoveCost estimate / grid-path map
  grid_paths: true              # try a shortcut grid path before OMPL
  sample_candidates: 4          # valid base samples per call; the nearest is kept
  belief_wait_s: 0.5            # node: wait this long for a belief newer than the request's
  world_wait_s: 3.0             # node: ... and this long for a world that has its goal surface
  export_dir: ""                # write each request's task as PDDL here ("" = off; docs/planner.md)

detect_cost:                    # DetectCost = min(max, c_a / bel) (Sec. II): planner and estimator
  c_a: 8.0                      # in MoveCost units (1 + metres driven); apartment: 8-12 reproduce
                                # the paper's order of looks (docs/planner.md)
  max: 1000.0                   # the clip (a belief of 0 costs this)
  radius_m: 0.35                # bel(x_p): particle mass within this of the aimed pose [m]
  view_share: true              # planner: bel(x_r, x_s, x_p0) = bel(x_r, x_s) x the share of the
                                # surface's belief the view sees (false: 1 / bel(x_r, x_s))

prior:                          # how a model's answer becomes the initial belief (docs/priors.md)
  source: calibrated            # model (the paper's: the answer as it is) | base_rate |
                                # model_x_base_rate | calibrated: answer and train base rate as
                                # fitted on val data of the world the prior serves
  world: housekeep              # housekeep (a real home) | benchmark (config/bench.yaml sets it)
  calibration:                  # the configured model's calibration per world
    housekeep: config/priors/gemma_housekeep.yaml   # fitted on Housekeep val objects
    benchmark: config/priors/gemma_bench.yaml       # fitted on generated val households
  room_weights: [0.2, 0.8]      # model_x_base_rate: (model, base rate) exponents
  surface_weights: [0.2, 0.9]
  room_from_surfaces: false     # true: bel(x_r) also from the surface answer's room masses
