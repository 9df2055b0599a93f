# A 12-point smoke sweep (a few seconds on 2 cores).
base: ../scenarios/example1.yaml
duration: 2.0
controllers:
  sliding: {controller.type: sliding}
  pi: {controller.type: pi}
  admittance: {controller.type: admittance}
grid:
  environment.stiffness: [1.0e2, 1.0e4]
  environment.damping: [0.0, 20.0]
