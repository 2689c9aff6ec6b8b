# The peers' timed silo discharge (../../../shared/peers/CASE.md), N = 50000: the settled packing that
# LIGGGHTS and LAMMPS start from, in a flat-bottomed square silo of inner width 64 mm; 1,000 steps with
# the orifice closed, then the 9 mm square orifice opens and the silo drains; particles whose centre
# goes below z = -15 mm are removed. dt = 1e-5 s and the neighbour skin 0.75 mm, as the peers use.
# The closed floor is the floor with the hole plus a plug over the hole; at t = 0.01 s the plug
# drops away at 5 m/s (no grain can follow it) and stops 20 mm down, out of reach (the peers swap
# the floor mesh instead).
# Run: build/release/apps/sandglass/sandglass run bench/peer-discharge/discharge_50000.yaml
#      build/release/bench/sandglass_discharge 50000 [threads]   (the timed loop, one table line)
time: {end: 0.08 s, step: 1e-5 s}
gravity: [0, 0, -9.81]
materials:
  alumina: {density: 3827 kg/m^3, youngs_modulus: 20 MPa, poisson_ratio: 0.3}
interactions:
  - materials: [alumina, alumina]
    restitution: 0.38
    static_friction: 0.34
    dynamic_friction: 0.34
    rolling: {model: type_c, coefficient: 0.13, damping: 0.3}
particles:
  file: ../../../shared/peers/data/packing_50000.data
  format: lammps_data
  material: alumina
walls:
  - {type: plane, material: alumina, point: [-32 mm, 0, 0], normal: [1, 0, 0]}
  - {type: plane, material: alumina, point: [32 mm, 0, 0], normal: [-1, 0, 0]}
  - {type: plane, material: alumina, point: [0, -32 mm, 0], normal: [0, 1, 0]}
  - {type: plane, material: alumina, point: [0, 32 mm, 0], normal: [0, -1, 0]}
  - {type: mesh, material: alumina, file: floor_open_50000.stl}
  - type: mesh
    material: alumina
    file: plug.stl
    motion:
      - {type: translate, start: 0.01 s, end: 0.014 s, velocity: [0, 0, -5]}
domain: {min: [-34 mm, -34 mm, -15 mm], max: [34 mm, 34 mm, 200 mm], outside: remove}
neighbor: {skin: 0.75 mm}
output:
  directory: out_50000
  interval: 5 ms
  particles_csv: false
  contacts_csv: false
  vtk: false
checkpoint: {enabled: false}
