# docs/robustness.md: example 1's plant and reference (ramp to 10 N in 1 s) against
# environments the controllers were not designed for, at 1 kHz.
name: robustness
base: ../scenarios/example1.yaml
duration: 10.0
controllers:
  sliding: {controller.type: sliding}                          # example1.yaml's design
  sliding_no_estimator: {controller.type: sliding, estimator.enabled: false}
  pi: {controller.type: pi}
  admittance: {controller.type: admittance}
grid:
  environment.stiffness: {log: [1.0e2, 1.0e5], n: 7}
  environment.damping: [0.0, 3.0, 10.0, 30.0, 100.0]
maps: {x: environment.stiffness, y: environment.damping}
