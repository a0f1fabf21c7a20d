# The transient section and the fatigue entry of issue 10, verbatim, on a small train with
# the nodes they name (motor, compressor).
name: issue example
materials:
  steel: {shear_modulus: 80 GPa, density: 7850 kg/m^3, fatigue: {stress_amplitude: 200 MPa, cycles: 1e6, exponent: 8, ultimate_strength: 750 MPa}}
shafts:
  line: {material: steel, sections: [{length: 1 m, outer_diameter: 200 mm, elements: 2}]}
disks:
  motor: {inertia: 450 kg*m^2}
  compressor: {inertia: 300 kg*m^2}
springs:
  coupling: {between: [motor, line.0], stiffness: 4 MN*m/rad}
  rotor: {between: [line.2, compressor], stiffness: 80 MN*m/rad}
operation: {driver: motor, speed: 1800 rpm}

transient:
  start: rest                 # rest (all speeds 0) | running (steady at operation.speed, static torques)
  duration: 10 s
  until: {speed: 98 %}        # optional stop: the driver reaches this share of its synchronous/rated speed
  motor:                      # the driving torque at operation.driver
    kind: synchronous         # asynchronous start of a synchronous motor
    line_frequency: 60 Hz
    pole_pairs: 2             # synchronous speed 60 f / p = 1800 rpm
    average_torque:   {slip: [1, 0], torque: [53.05 kN*m, 63.66 kN*m]}   # tables over slip s = 1 - n/n_sync, linear
    pulsating_torque: {slip: [1, 0], torque: [26.53 kN*m, 5.31 kN*m]}    # T_avg(s) + T_p(s) sin(phi), dphi/dt = 2 s omega_line
    # kind: induction -> average_torque only (a torque-speed curve); kind: table -> {time: [...], torque: [...]}
  resisting:                  # torques that oppose the motion (loads, friction), on any node
    compressor: {at: compressor, torque: {value: 13.26 kN*m, at_speed: 1800 rpm, exponent: 2}}
  events:                     # torques added at given times, on any node
    fault: {at: motor, start: 0 s, kind: short_circuit, line_frequency: 60 Hz,
            amplitudes: [6.0, -3.0], time_constant: 80 ms, base: 53.05 kN*m}
            # base x sum_h a_h exp(-t/tau) sin(h omega_line t): 1x and 2x line components
    step: {at: compressor, start: 0.5 s, torque: -26.5 kN*m}     # a step; ramp: {..., rise: 50 ms}
  output_step: 1 ms           # sampling of the stored histories
