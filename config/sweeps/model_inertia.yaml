# docs/robustness.md ("Model error"): example1_real_sensor.yaml's plant, sensor (0.05 N noise,
# 0.01 N quantum, one sample of delay) and timing, with the truth differing from what the
# controller believes: the tool inertia environment.inertia (x the model's 1 kg, controller.H_e)
# and the link masses the model has (model.link_masses_scale: x the true ones). Three noise
# realisations per cell. sliding_robust is example1_real_sensor_robust.yaml's design (the
# shipped one with estimator.inertia and the joints' disturbance observer); pi and admittance
# keep their present gains (docs/robustness.md, "Gains").
name: model_inertia
base: ../scenarios/example1_real_sensor.yaml
duration: 10.0
controllers:
  sliding: {controller.type: sliding}
  sliding_robust: {controller.type: sliding, estimator.inertia: true,
                   observer.disturbance_bandwidth: 30.0, observer.disturbance_deadband: 0.01}
  pi: {controller.type: pi}
  admittance: {controller.type: admittance}
grid:
  environment.inertia: [0.5, 0.75, 1.0, 1.5, 2.0, 3.0]
  model.link_masses_scale: [0.8, 0.9, 1.0, 1.1, 1.2]
  sensor.seed: [1, 2, 3]
maps: {x: environment.inertia, y: model.link_masses_scale}
