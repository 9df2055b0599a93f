# Sensor noise (white, N standard deviation) against stiffness at 1 kHz (docs/robustness.md).
name: noise
base: ../scenarios/example1.yaml
duration: 10.0
controllers:
  sliding: {controller.type: sliding}
  sliding_no_estimator: {controller.type: sliding, estimator.enabled: false}
  pi: {controller.type: pi}
  admittance: {controller.type: admittance}
grid:
  environment.stiffness: {log: [1.0e2, 1.0e5], n: 7}
  sensor.noise_std: [0.0, 0.01, 0.1, 1.0]
maps: {x: environment.stiffness, y: sensor.noise_std}
