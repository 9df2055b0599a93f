# docs/robustness.md ("Realistic sensor"): example1_real_sensor.yaml's plant and reference
# against environments it was not designed for, at 1 kHz, with 0.5 N of noise with the same
# quantum and delay, three noise realisations per cell. The sliding design is told the sensor
# (as from its datasheet): observer.force_noise 0.5 N; observer.force_drift 1e-2 N^2/s and the
# estimator's normalised gain 100 1/s (400 in the design) are the two gains retuned for a 100x
# noise variance (docs/robustness.md measures each choice).
name: real_sensor_noisy
base: ../scenarios/example1_real_sensor.yaml
duration: 10.0
fixed: {sensor.noise_std: 0.5, observer.force_noise: 0.5, observer.force_drift: 1.0e-2,
        estimator.gamma: 100.0}
controllers:
  sliding: {controller.type: sliding}                          # the real-sensor design
  pi: {controller.type: pi}
  admittance: {controller.type: admittance}
grid:
  environment.stiffness: {log: [1.0e2, 1.0e5], n: 7}
  environment.damping: [0.0, 10.0, 30.0, 100.0]
  sensor.seed: [1, 2, 3]
maps: {x: environment.stiffness, y: environment.damping}
