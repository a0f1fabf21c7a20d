# Representative belt-conveyor drive on a frequency converter: motor, rubber tyre coupling,
# two-stage helical gearbox, grid coupling to the drive pulley, and the belt with its load
# (one equivalent inertia on the belt's elasticity). Plausible data, not any manufacturer's.
#
# What it shows in `torvib resonance`: a speed range (80..100 % speed), so every excitation is
# a band; a fixed line frequency with its 2nd harmonic; an order of the pulley's speed (12
# lagging segments); and the tyre coupling's dynamic stiffness known only within a range,
# which turns the coupling mode into a band that reaches into the 50 Hz margin band. The
# drivetrain is free (no frame), so mode 1 is a rigid-body mode and is never checked.
name: Belt conveyor drive, 250 kW, variable speed (representative)

materials:
  steel: {shear_modulus: 80.8 GPa, density: 7850 kg/m^3}

shafts:
  input:
    material: steel
    sections:
      - {length: 250 mm, outer_diameter: 72 mm, elements: 3}
    stations: {coupling: 0, pinion: 3}
  intermediate:
    material: steel
    sections:
      - {length: 380 mm, outer_diameter: 110 mm, elements: 4}
    stations: {wheel: 1, pinion: 3}
  output:
    material: steel
    sections:
      - {length: 700 mm, outer_diameter: 170 mm, elements: 5}
    stations: {wheel: 1, coupling: 5}

disks:
  motor: {inertia: 4.2 kg*m^2}
  coupling_motor_half: {inertia: 0.35 kg*m^2}
  coupling_gear_half: {at: input.coupling, inertia: 0.30 kg*m^2}
  pinion_1: {at: input.pinion, inertia: 0.05 kg*m^2}
  wheel_1: {at: intermediate.wheel, inertia: 1.9 kg*m^2}
  pinion_2: {at: intermediate.pinion, inertia: 0.4 kg*m^2}
  wheel_2: {at: output.wheel, inertia: 28 kg*m^2}
  grid_coupling: {at: output.coupling, inertia: 6 kg*m^2}
  pulley: {inertia: 450 kg*m^2}
  belt_and_load: {inertia: 16000 kg*m^2}    # belt and material, reflected to the pulley

springs:
  motor_shaft: {between: [motor, coupling_motor_half], stiffness: 4.5 MN*m/rad}
  tyre_coupling: {between: [coupling_motor_half, input.coupling], stiffness: 65 kN*m/rad}
  pulley_shaft: {between: [output.coupling, pulley], stiffness: 14 MN*m/rad}
  belt: {between: [pulley, belt_and_load], stiffness: 14 MN*m/rad}

gear_meshes:
  stage_1:
    pinion: {at: input.pinion, teeth: 19}
    wheel: {at: intermediate.wheel, teeth: 77}
    normal_module: 4 mm
    pressure_angle: 20 deg
    helix_angle: 12 deg
    face_width: 70 mm
    stiffness_per_width: 18 N/(mm*um)
  stage_2:
    pinion: {at: intermediate.pinion, teeth: 17}
    wheel: {at: output.wheel, teeth: 83}
    normal_module: 8 mm
    pressure_angle: 20 deg
    helix_angle: 10 deg
    face_width: 130 mm
    stiffness_per_width: 18 N/(mm*um)

operation:
  driver: motor
  speed: {min: 1200 rpm, max: 1500 rpm}

resonance:
  mesh_harmonics: 2
  separation_margin: 10 %
  running_orders: [1, 2]
  frequencies:
    line: {frequency: 50 Hz, harmonics: 2}
  orders:
    lagging: {of: pulley, order: 12}
  ranges:
    tyre_coupling.stiffness: [45 kN*m/rad, 85 kN*m/rad]
