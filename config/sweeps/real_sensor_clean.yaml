# docs/robustness.md ("Realistic sensor"): example1_real_sensor.yaml's plant and reference
# against environments it was not designed for, at 1 kHz, with a noise-free sensor with the same delay (the controllers unchanged).
name: real_sensor_clean
base: ../scenarios/example1_real_sensor.yaml
duration: 10.0
fixed: {sensor.noise_std: 0.0, sensor.quantum: 0.0}
controllers:
  sliding: {controller.type: sliding}                          # the real-sensor design
  pi: {controller.type: pi}
  admittance: {controller.type: admittance}
grid:
  environment.stiffness: {log: [1.0e2, 1.0e5], n: 7}
  environment.damping: [0.0, 10.0, 30.0, 100.0]
maps: {x: environment.stiffness, y: environment.damping}
