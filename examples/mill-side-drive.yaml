# Representative cement-mill side drive: motor, flexible coupling, two-stage gearbox with a power
# split to two output shafts, each output pinion on a gear coupling and meshing with the mill's
# girth gear (taken as the rigid frame). Plausible data, not any manufacturer's.
name: Cement mill side drive, 6 MW (representative)

materials:
  steel: {shear_modulus: 80.8 GPa, density: 7850 kg/m^3, allowable_shear_stress: 30 MPa, allowable_transient_shear_stress: 190 MPa}

shafts:
  input:
    material: steel
    sections:
      - {length: 200 mm, outer_diameter: 160 mm, elements: 2}
      - {length: 550 mm, outer_diameter: 190 mm, elements: 4}
      - {length: 400 mm, outer_diameter: 240 mm, elements: 4}
      - {length: 500 mm, outer_diameter: 170 mm, elements: 4}
    stations: {coupling: 0, pinion: 8, aux_coupling: 13}
  intermediate:
    material: steel
    sections:
      - {length: 300 mm, outer_diameter: 220 mm, elements: 3}
      - {length: 450 mm, outer_diameter: 260 mm, elements: 4}
      - {length: 500 mm, outer_diameter: 240 mm, elements: 5}
    stations: {wheel: 3, pinion: 9}
  output_a: &output
    material: steel
    sections:
      - {length: 350 mm, outer_diameter: 280 mm, elements: 3}
      - {length: 600 mm, outer_diameter: 300 mm, elements: 5}
      - {length: 250 mm, outer_diameter: 260 mm, elements: 2}
    stations: {wheel: 2, gear_coupling: 10}
  output_b: *output

disks:
  motor: {inertia: 420 kg*m^2}                 # no `at`: a rigid body with a node of its own
  coupling_motor_half: {inertia: 18 kg*m^2}
  coupling_gear_half: {at: [input.0, input.1], inertia: 22 kg*m^2}
  aux_coupling: {at: [input.13, input.14], inertia: 4 kg*m^2}
  wheel_2: {at: intermediate.wheel, inertia: 48 kg*m^2}
  pinion_3: {at: intermediate.pinion, inertia: 6.5 kg*m^2}
  wheel_3a: {at: output_a.wheel, inertia: 38 kg*m^2}
  wheel_3b: {at: output_b.wheel, inertia: 38 kg*m^2}
  pinion_a: {inertia: 28 kg*m^2}
  pinion_b: {inertia: 28 kg*m^2}

springs:
  motor_shaft: {between: [motor, coupling_motor_half], stiffness: 28 MN*m/rad}
  pencoflex: {between: [coupling_motor_half, input.coupling], stiffness: 2.5 MN*m/rad,
              relative_damping: 0.6, rated_vibratory_torque: 20 kN*m}
  # each output pinion sits on its shaft on a gear coupling (an inner gear mesh whose teeth
  # all engage at once: a stiff torsional spring, no mesh-frequency excitation)
  gear_coupling_a: {between: [output_a.gear_coupling, pinion_a], stiffness: 900 MN*m/rad}
  gear_coupling_b: {between: [output_b.gear_coupling, pinion_b], stiffness: 900 MN*m/rad}

gear_meshes:
  stage_1:
    pinion: {at: input.pinion, teeth: 27}
    wheel: {at: intermediate.wheel, teeth: 83}
    normal_module: 10 mm
    pressure_angle: 20 deg
    helix_angle: 10 deg
    face_width: 190 mm
    stiffness_per_width: 20 N/(mm*um)
  stage_2a: &stage_2
    pinion: {at: intermediate.pinion, teeth: 23}
    wheel: {at: output_a.wheel, teeth: 41}
    normal_module: 16 mm
    pressure_angle: 20 deg
    helix_angle: 8 deg
    face_width: 300 mm
    stiffness_per_width: 20 N/(mm*um)
  stage_2b:
    <<: *stage_2
    wheel: {at: output_b.wheel, teeth: 41}
  girth_a: &girth
    pinion: {at: pinion_a, teeth: 19}
    wheel: {ground: true, teeth: 228}
    normal_module: 22 mm
    pressure_angle: 20 deg
    helix_angle: 0 deg
    face_width: 450 mm
    stiffness_per_width: 20 N/(mm*um)
  girth_b:
    <<: *girth
    pinion: {at: pinion_b, teeth: 19}

# The 6 MW induction motor runs direct on line from the 50 Hz grid (3 pole pairs: see the
# transient below): its air-gap torque has components at 1x and 2x the line frequency, which
# the resonance check takes as excitations (`line 1x`, `line 2x`).
operation:
  driver: motor
  speed: 990 rpm
  power: 6 MW
  line_frequency: 50 Hz

damping: {modal: 1.5 %}

# harmonic excitations for `torvib response`: transmission errors of the meshes (amplitudes of
# mesh harmonics 1, 2, 3) and the motor's torque pulsation at twice the line frequency
loads:
  stage_1_te: {mesh: stage_1, transmission_error: [4 um, 1.5 um, 0.6 um]}
  stage_2a_te: {mesh: stage_2a, transmission_error: [6 um, 2 um, 1 um]}
  stage_2b_te: {mesh: stage_2b, transmission_error: [6 um, 2 um, 1 um]}
  girth_a_te: {mesh: girth_a, transmission_error: [15 um, 5 um, 2 um]}
  girth_b_te: {mesh: girth_b, transmission_error: [15 um, 5 um, 2 um]}
  motor_2f: {at: motor, torque: 290 N*m, frequency: 100 Hz}

resonance:
  mesh_harmonics: 3
  separation_margin: 10 %

# A direct-on-line start of the 6 MW induction motor (50 Hz, 3 pole pairs: 1000 rpm
# synchronous, 990 rpm at rated load) against the charged mill. The modal model takes the
# girth gear as the frame; in this run it turns with the mill's inertia (ground_gears), and
# the mill's charge resists at its own speed. `torvib transient examples/mill-side-drive.yaml`
# Its peak shaft stresses are checked against the steel's allowable_transient_shear_stress,
# the peak of a rare event: 190 MPa, 2/3 of the shear yield Re / sqrt(3) = 289 MPa of a
# quenched and tempered 42CrMo4 shaft of 160-250 mm (EN 10083-3: Re >= 500 MPa); its
# allowable_shear_stress (30 MPa) is the amplitude limit of continuous vibration, for
# `torvib response`.
transient:
  start: rest
  duration: 6 s
  ground_gears: {name: mill, inertia: 1.5e6 kg*m^2}   # shell, liners and charge
  motor:
    kind: induction                 # a torque-speed curve: average torque over slip
    line_frequency: 50 Hz
    pole_pairs: 3
    average_torque:
      slip:   [1, 0.7, 0.3, 0.1, 0.06, 0.03, 0.01, 0]
      torque: [92.6 kN*m, 81 kN*m, 95 kN*m, 125 kN*m, 139 kN*m, 110 kN*m, 57.9 kN*m, 0 kN*m]
  resisting:
    charge: {at: mill, torque: {speeds: [0 rpm, 1 rpm, 15 rpm], values: [3.0 MN*m, 3.4 MN*m, 3.8 MN*m]}}
  events:
    switch_on: {at: motor, start: 0 s, kind: short_circuit, line_frequency: 50 Hz,
                amplitudes: [2.0], time_constant: 30 ms, base: 57.9 kN*m}   # the inrush
  output_step: 1 ms
