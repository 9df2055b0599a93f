# How the control rate limits each controller (docs/robustness.md), undamped environment.
name: rate
base: ../scenarios/example1.yaml
duration: 10.0
controllers:
  sliding: {controller.type: sliding}
  sliding_no_estimator: {controller.type: sliding, estimator.enabled: false}
  pi: {controller.type: pi}
  admittance: {controller.type: admittance}
grid:
  environment.stiffness: {log: [1.0e2, 1.0e5], n: 7}
  simulation.control_rate: [250.0, 500.0, 1000.0, 2000.0, 4000.0]
maps: {x: environment.stiffness, y: simulation.control_rate}
