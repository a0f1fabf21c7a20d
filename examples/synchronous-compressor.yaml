# A 10 MW synchronous motor (4 poles, 60 Hz: 1800 rpm) driving a low-pressure compressor
# directly and, through a speed-increasing gearbox behind it, a high-pressure compressor.
# API 617 asks for the time-domain analysis of its asynchronous start: the air-gap torque
# pulsates at twice the slip frequency, sweeping from 120 Hz down to 0 and crossing every
# mode below it. Representative data, not any manufacturer's.
#
#   torvib transient examples/synchronous-compressor.yaml                       # the start-up
#   torvib transient examples/synchronous-compressor.yaml --case short_circuit  # a fault
#   torvib transient examples/synchronous-compressor.yaml --case load_step      # a load step
name: Synchronous-motor compressor train, 10 MW (representative)

materials:
  steel:
    shear_modulus: 80 GPa
    density: 7850 kg/m^3
    allowable_transient_shear_stress: 250 MPa   # peak shear stress of the shafts in a transient
    fatigue: {stress_amplitude: 200 MPa, cycles: 1e6, exponent: 8, ultimate_strength: 750 MPa}

shafts:
  lp_shaft:                              # coupling hub to the LP compressor rotor
    material: steel
    sections:
      - {length: 300 mm, outer_diameter: 150 mm, elements: 8, stress_concentration: 1.6}
      - {length: 900 mm, outer_diameter: 220 mm, elements: 16}
    stations: {hub: 0, rotor: 24}
  gear_shaft:                            # LP compressor rotor to the bull gear
    material: steel
    sections:
      - {length: 700 mm, outer_diameter: 180 mm, elements: 16, stress_concentration: 1.3}
    stations: {rotor: 0, bull_gear: 16}
  hp_shaft:                              # pinion to the HP compressor impellers
    material: steel
    sections:
      - {length: 250 mm, outer_diameter: 110 mm, elements: 8}
      - {length: 500 mm, outer_diameter: 125 mm, elements: 12, stress_concentration: 1.5}
    stations: {pinion: 0, impeller: 20}

disks:
  motor: {inertia: 450 kg*m^2}           # rotor of the synchronous motor (a node of its own)
  coupling_hub: {at: lp_shaft.hub, inertia: 12 kg*m^2}
  compressor: {inertia: 320 kg*m^2}      # the LP compressor rotor (a node of its own)
  bull_gear: {at: gear_shaft.bull_gear, inertia: 55 kg*m^2}
  pinion: {at: hp_shaft.pinion, inertia: 1.1 kg*m^2}
  hp_compressor: {at: hp_shaft.impeller, inertia: 14 kg*m^2}

springs:
  coupling: {between: [motor, lp_shaft.hub], stiffness: 3.5 MN*m/rad,   # motor shaft + coupling
             relative_damping: 0.4, rated_torque: 180 kN*m}
  lp_fit_in: {between: [lp_shaft.rotor, compressor], stiffness: 90 MN*m/rad}
  lp_fit_out: {between: [compressor, gear_shaft.rotor], stiffness: 90 MN*m/rad}

gear_meshes:
  speed_increaser:
    pinion: {at: hp_shaft.pinion, teeth: 31}
    wheel: {at: gear_shaft.bull_gear, teeth: 127}
    normal_module: 8 mm
    pressure_angle: 20 deg
    helix_angle: 10 deg
    face_width: 220 mm
    stiffness_per_width: 18 N/(mm*um)

damping:
  modal: 2 %

resonance:                   # the mesh frequency (3.8 kHz) and the modes up to 5 kHz
  mesh_harmonics: 1
  max_frequency: 5 kHz

operation:
  driver: motor
  speed: 1800 rpm

transient:
  start: rest                 # rest (all speeds 0) | running (steady at operation.speed, static torques)
  duration: 10 s
  until: {speed: 98 %}        # stop once the driver reaches 98 % of its synchronous speed
  motor:
    kind: synchronous         # asynchronous start of a synchronous motor
    line_frequency: 60 Hz
    pole_pairs: 2             # synchronous speed 60 f / p = 1800 rpm
    average_torque:   {slip: [1, 0.5, 0], torque: [53.05 kN*m, 58 kN*m, 63.66 kN*m]}
    pulsating_torque: {slip: [1, 0.5, 0], torque: [26.53 kN*m, 15 kN*m, 5.31 kN*m]}
    synchronous_stiffness: 210 kN*m/rad   # in synchronism (running start): against the field
    synchronous_damping: 9 kN*m*s/rad
  resisting:
    compressor: {at: compressor, torque: {value: 13.26 kN*m, at_speed: 1800 rpm, exponent: 2}}
    hp_compressor: {at: hp_shaft.impeller, torque: {value: 6.47 kN*m, at_speed: 7374 rpm,
                                                exponent: 2}}
  events:
    switch_on: {at: motor, start: 0 s, kind: short_circuit, line_frequency: 60 Hz,
                amplitudes: [1.5], time_constant: 40 ms, base: 53.05 kN*m}   # the inrush
  events_required: 5000       # starts over the train's life
  cases:
    short_circuit:            # a two-phase terminal fault in operation
      start: running
      duration: 1.5 s
      until: null
      events:
        fault: {at: motor, start: 0.1 s, kind: short_circuit, line_frequency: 60 Hz,
                amplitudes: [6.0, -3.0], time_constant: 80 ms, base: 53.05 kN*m}
      events_required: 10
    load_step:                # the HP compressor surges: its torque jumps up, then back
      start: running
      duration: 2 s
      until: null
      events:
        surge: {at: hp_shaft.impeller, start: 0.2 s, torque: -6.5 kN*m, rise: 20 ms}
        recover: {at: hp_shaft.impeller, start: 0.7 s, torque: 6.5 kN*m, rise: 50 ms}
      events_required: 10000
