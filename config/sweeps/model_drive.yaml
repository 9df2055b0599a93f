# docs/robustness.md ("Model error"): example1_real_sensor.yaml's plant, sensor and timing with
# the joints' drives the controller does not model: Coulomb friction (drive.coulomb, N m per
# joint, with viscous friction 0.5 N m s/rad in every cell) and a first-order torque lag
# (drive.lag_ms per joint). Three noise realisations per cell; controllers as model_inertia.yaml.
name: model_drive
base: ../scenarios/example1_real_sensor.yaml
duration: 10.0
fixed: {drive.viscous: [0.5, 0.5]}
controllers:
  sliding: {controller.type: sliding}
  sliding_robust: {controller.type: sliding, estimator.inertia: true,
                   observer.disturbance_bandwidth: 30.0, observer.disturbance_deadband: 0.01}
  pi: {controller.type: pi}
  admittance: {controller.type: admittance}
grid:
  drive.coulomb: [0.0, 0.5, 1.0, 1.5, 2.0]
  drive.lag_ms: [0.0, 1.0, 2.0, 3.5, 5.0]
  sensor.seed: [1, 2, 3]
maps: {x: drive.coulomb, y: drive.lag_ms}
