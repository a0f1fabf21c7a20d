# Representative variable-speed marine propulsion: an electric motor drives a fixed-pitch
# propeller through a highly flexible coupling and a single-stage reduction gear. The propeller's
# blade-pass torque (5 blades) grows with the square of its speed; the converter adds a torque
# ripple at 12 times the motor speed. Plausible data, not any manufacturer's.
name: Propeller drive, 8 MW variable speed (representative)

damping:
  modal: 1 %

materials:
  steel: {shear_modulus: 80.8 GPa, density: 7850 kg/m^3, loss_factor: 0.002,
          allowable_shear_stress: 40 MPa}

shafts:
  input:
    material: steel
    sections:
      - {length: 1.2 m, outer_diameter: 320 mm, elements: 4}
    stations: {coupling: 0, pinion: 4}
  propeller_shaft:
    material: steel
    sections:
      - {length: 2 m, outer_diameter: 600 mm, elements: 4, stress_concentration: 1.4}
      - {length: 22 m, outer_diameter: 560 mm, elements: 44}
    stations: {wheel: 0, propeller: 48}

disks:
  motor: {inertia: 900 kg*m^2}
  coupling_hub: {inertia: 60 kg*m^2}
  pinion: {at: input.pinion, inertia: 45 kg*m^2}
  wheel: {at: propeller_shaft.wheel, inertia: 9000 kg*m^2}
  propeller: {at: propeller_shaft.propeller, inertia: 60000 kg*m^2,
              damping: 180 kN*m*s/rad}     # dT/domega of the propeller in water

springs:
  rotor_shaft: {between: [motor, coupling_hub], stiffness: 60 MN*m/rad}
  flexible_coupling: {between: [coupling_hub, input.coupling], stiffness: 6 MN*m/rad,
                      relative_damping: 0.8, rated_vibratory_torque: 40 kN*m}

gear_meshes:
  reduction:
    pinion: {at: input.pinion, teeth: 17}
    wheel: {at: propeller_shaft.wheel, teeth: 120}
    normal_module: 20 mm
    pressure_angle: 20 deg
    helix_angle: 12 deg
    face_width: 500 mm
    stiffness_per_width: 18 N/(mm*um)

operation:
  driver: motor
  speed: {min: 150 rpm, max: 600 rpm}
  power: 8 MW
  absorbed: {propeller_shaft.propeller: 100 %}

loads:
  blade_pass:
    at: propeller_shaft.propeller
    order: 5                                  # 5 blades, order of the propeller's speed
    torque: {value: 60 kN*m, at_speed: 85 rpm, exponent: 2}
  converter_ripple:
    at: motor
    order: 12
    torque: {speeds: [0 rpm, 300 rpm, 600 rpm], values: [0 N*m, 1.5 kN*m, 2.5 kN*m]}
  reduction_te:
    mesh: reduction
    transmission_error: [5 um, 2 um]

resonance:
  mesh_harmonics: 2
  running_orders: [1, 2]
  orders:
    blade_pass: {of: propeller_shaft.propeller, order: 5}
    converter: {of: motor, order: 12}
