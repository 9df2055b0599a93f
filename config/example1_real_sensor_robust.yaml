# Node parameters for scenario 'example1_real_sensor_robust' (generated from config/scenarios/example1_real_sensor_robust.yaml by `sliding-force param export`; do not edit)
# mode realtime: the design declares 1 period of actuation delay, so an effort has 2 periods to
# arrive
/**/plant_sim:
  ros__parameters:
    arm:
      lengths: [1.0, 1.0]
      masses: [10.0, 10.0]
      mass_model: point
      gravity: [0.0, 0.0]
      initial_joint_positions: [0.0, 1.5707963267948966]
      payload: 0.0
      joint_names: [joint1, joint2]
    drive:
      viscous: [0.0, 0.0]
      coulomb: [0.0, 0.0]
      stiction: [0.0, 0.0]
      stribeck_velocity: [0.01, 0.01]
      smoothing_velocity: [0.001, 0.001]
      max_torque: [1000000.0, 1000000.0]
      lag_ms: [0.0, 0.0]
    sensor:
      stiffness: [10000.0, 10000.0]
      angle: 0.0
      noise_std: 0.05
      bias: [0.0, 0.0]
      quantum: 0.01
      seed: 1
      delay_periods: 1
    environment:
      inertia: [1.0, 0.0, 0.0, 1.0]
      damping: [0.0, 0.0, 0.0, 0.0]
      stiffness_model: linear
      stiffness: [1000.0, 0.0, 0.0, 1000.0]
      slope: 500000.0
      knee: 0.002
      plateau: 500.0
      coupling: -10.0
      contact: bilateral
      surface: [0.0, 0.0]
    simulation:
      control_rate: 1000.0
      integration_step: 0.0005
      actuation_delay_periods: 1
      duration: 10.0
    limits:
      max_joint_speed: 50.0
      max_displacement: 0.5
      max_force: 100000.0
    fault:
      dropout_start: -1.0
      dropout_duration: 0.1
      noise_start: -1.0
      noise_duration: 0.1
      noise_std: 1.0
      noise_seed: 1
      delay_start: -1.0
      delay_duration: 1.0
      delay_periods: 10
      nan_time: -1.0
      nan_count: 1
      nan_spacing: 1
      stiffness_step_time: -1.0
      stiffness_step_factor: 10.0
    mode: realtime
    executor: events
    thread_priority: 0
    cpu_affinity: []
    deadline_periods: 0
    sensor_reliability: reliable
    start_timeout: 30.0
    paused: false
    viz:
      rate: 30.0
      force_scale: 0.02
      deformation_scale: 1.0
/**/sliding_force_controller:
  ros__parameters:
    arm:
      lengths: [1.0, 1.0]
      masses: [10.0, 10.0]
      mass_model: point
      gravity: [0.0, 0.0]
      initial_joint_positions: [0.0, 1.5707963267948966]
      payload: 0.0
      joint_names: [joint1, joint2]
    model:
      link_masses_scale: [1.0, 1.0]
      link_lengths_scale: [1.0, 1.0]
      payload_scale: 1.0
      sensor_stiffness_scale: [1.0, 1.0]
    sensor:
      stiffness: [10000.0, 10000.0]
      angle: 0.0
    controller:
      type: sliding
      Lambda: [5.0, 5.0]
      N: [50.0, 50.0]
      G: [35.0, 0.0, 0.0, 35.0]
      delta: 3000.0
      K_e_hat: [10000.0, 0.0, 0.0, 10000.0]
      C_e_hat: [0.0, 0.0, 0.0, 0.0]
      D_k: [3.0, 0.0, 0.0, 3.0]
      D_c: [0.0, 0.0, 0.0, 0.0]
      H_e: [1.0, 0.0, 0.0, 1.0]
      switching: saturation
      phi: [1000.0, 1000.0]
      bound: elementwise
      absorption: squared
      epsilon: 0.0001
      force_rate_cutoff_hz: 0.0
      phi_rate: 100.0
    observer:
      enabled: true
      force_noise: 0.0501
      force_drift: 3.0e-05
      accel_noise: 0.0
      delay_periods: 2
      damping: 63.0
      input_ramp: true
      model_change_variance: true
      reference_model: true
      reference_damping: 3.0
      reference_stiffness_time: 0.1
      reference_absorption: true
      disturbance_bandwidth: 30.0
      disturbance_deadband: 0.01
    estimator:
      enabled: true
      gamma: 400.0
      normalised: true
      mu: 1.0e-08
      structure: diagonal
      start_time: 0.0
      bound_update: true
      min_deflection: 1.0e-05
      filter_bandwidth: 30.0
      projection: true
      k_min: 10.0
      k_max: 1000000.0
      damping: true
      inertia: true
      inertia_range: [0.25, 4.0]
    pi:
      K_p: [3.0, 3.0]
      K_i: [10.0, 10.0]
      K_v: [100.0, 200.0]
      integral_limit: 100.0
    admittance:
      mass: [1.0, 1.0]
      damping: [200.0, 200.0]
      stiffness: [0.0, 0.0]
      K_pd: [2500.0, 2500.0]
      K_dd: [100.0, 100.0]
    reference:
      kind: ramp
      value: [10.0, 10.0]
      initial: [0.0, 0.0]
      start: 0.0
      ramp_time: 1.0
      amplitude: [0.0, 0.0]
      frequency_hz: 0.5
      frequency_end_hz: 5.0
      sweep_time: 10.0
      hold_time: 3.0
      release_time: 1.0
      waypoints: [0.0, 0.0, 0.0, 1.0, 10.0, 10.0]
      blend_time: 0.5
    approach:
      enabled: false
      speed: 0.02
      contact_speed: 0.005
      slow_distance: 0.004
      accel_time: 0.3
      surface: [0.0, 0.0]
      search: 0.005
      threshold: 1.0
      touch_level: 0.2
      debounce: 3
      touch_on_arm: true
      handover_time: 0.5
      fade_time: 0.02
      kp: 400.0
      kv: 40.0
      retract: 0.005
      retract_time: 1.0
      start_moving: true
      handover_rate: true
      seed_stiffness: true
      refine_time: 0.2
      release_level: 0.3
      estimate_after: 0.3
      hold_estimate: 0.5
    simulation:
      control_rate: 1000.0
      actuation_delay_periods: 1
    safety:
      max_effort: [1000000.0, 1000000.0]
      max_effort_rate: [1000000.0, 1000000.0]
      timeout_periods: 20
      safe_mode: hold_decay
      hold_time: 0.01
      decay_time: 0.02
      blend_time: 0.05
      max_force: 10000.0
      max_joint_speed: 100.0
    mode: realtime
    executor: events
    thread_priority: 0
    cpu_affinity: []
    sensor_reliability: reliable
    reference_timeout_periods: 100
    exit_when_plant_done: false
