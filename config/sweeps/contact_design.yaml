# docs/robustness.md ("Contact"): approach_real_sensor.yaml's two-speed approach (50 mm/s,
# slowing to 5 mm/s from 4.5 mm before the told surface) against surfaces of 10^2 ... 10^5
# N/m placed -3 ... +3 mm (both axes) from where the controller is told (15 mm), with the
# realistic sensor (sensor.seed 1-3); every law with the same approach logic.
name: contact_design
base: ../scenarios/approach_real_sensor.yaml
duration: 14.0
fixed:
  approach.speed: 0.05
  approach.surface: [0.015, 0.015]
controllers:
  sliding: {controller.type: sliding}                             # the approach design (eq. 18 off)
  sliding_eq18: {controller.type: sliding, controller.absorption: squared}   # with eq. 18
  pi: {controller.type: pi}
  admittance: {controller.type: admittance}
grid:
  environment.stiffness: [1.0e2, 1.0e3, 1.0e4, 1.0e5]
  environment.surface: [0.012, 0.0135, 0.015, 0.0165, 0.018]
  sensor.seed: [1, 2, 3]
maps: {x: environment.stiffness, y: environment.surface}
