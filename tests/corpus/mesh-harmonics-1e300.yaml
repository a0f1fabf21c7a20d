# issue 13: mesh_harmonics 1e300 passed check; resonance grew past 5.6 GB
name: Compressor train, 2 MW (representative)
materials:
  steel:
    shear_modulus: 79.3 GPa
    density: 7850 kg/m^3
shafts:
  low_speed:
    material: steel
    sections:
    - length: 300 mm
      outer_diameter: 140 mm
      elements: 3
    - length: 400 mm
      outer_diameter: 180 mm
      elements: 4
    stations:
      coupling: 0
      wheel: 5
  high_speed:
    material: steel
    sections:
    - length: 250 mm
      outer_diameter: 90 mm
      elements: 3
    - length: 600 mm
      outer_diameter: 110 mm
      inner_diameter: 40 mm
      elements: 6
    stations:
      pinion: 2
      impeller: 9
disks:
  motor:
    inertia: 95 kg*m^2
  coupling_hub:
    at: low_speed.coupling
    inertia: 3.2 kg*m^2
  bull_gear:
    at: low_speed.wheel
    inertia: 24 kg*m^2
  pinion:
    at: high_speed.pinion
    inertia: 0.35 kg*m^2
  impeller:
    at: high_speed.impeller
    inertia: 4.8 kg*m^2
springs:
  disc_coupling:
    between:
    - motor
    - low_speed.coupling
    stiffness: 1.6 MN*m/rad
gear_meshes:
  speed_increaser:
    pinion:
      at: high_speed.pinion
      teeth: 31
    wheel:
      at: low_speed.wheel
      teeth: 157
    normal_module: 6 mm
    pressure_angle: 20 deg
    helix_angle: 12 deg
    face_width: 160 mm
    stiffness_per_width: 18 N/(mm*um)
operation:
  driver: motor
  speed: 1490 rpm
resonance:
  mesh_harmonics: 1.0e+300
  separation_margin: 10 %
