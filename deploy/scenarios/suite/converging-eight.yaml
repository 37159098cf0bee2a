# Converging formations: two columns of four start 600 m either side of the
# track and must swap sides (their slots are mirrored), so every UAV's path
# crosses the other column's; d_min = 200 m and a 2 km radio: separation and
# links bind while they cross. No threats: the couplings are the problem.
name: converging-eight
time:    {dt: 1.0, duration: 150, horizon: 20}
limits:  {v_min: 15, v_max: 80, dv_max: 5, yaw_rate_max_deg: 2, climb_rate_max: 10}
safety:  {d_min: 200, comm_range: 2000, link_margin: 300, terrain_clearance: 100}
solver:  {max_iter: 100, tol: 0.01}
energy:  {c1: 9.26e-4, c2: 2250}
leader:  {position: [0, 0, 1500], velocity: [40, 0, 0]}
uavs:
  - {id: 1, role: reconnaissance, position: [0, 600, 1500],     heading_deg: 0, speed: 40, slot: [0, -600, 0],     weight: 0.125}
  - {id: 2, role: reconnaissance, position: [-300, 600, 1500],  heading_deg: 0, speed: 40, slot: [-300, -600, 0],  weight: 0.125}
  - {id: 3, role: reconnaissance, position: [-600, 600, 1500],  heading_deg: 0, speed: 40, slot: [-600, -600, 0],  weight: 0.125}
  - {id: 4, role: reconnaissance, position: [-900, 600, 1500],  heading_deg: 0, speed: 40, slot: [-900, -600, 0],  weight: 0.125}
  - {id: 5, role: reconnaissance, position: [0, -600, 1500],    heading_deg: 0, speed: 40, slot: [-150, 600, 0],   weight: 0.125}
  - {id: 6, role: reconnaissance, position: [-300, -600, 1500], heading_deg: 0, speed: 40, slot: [-450, 600, 0],   weight: 0.125}
  - {id: 7, role: reconnaissance, position: [-600, -600, 1500], heading_deg: 0, speed: 40, slot: [-750, 600, 0],   weight: 0.125}
  - {id: 8, role: reconnaissance, position: [-900, -600, 1500], heading_deg: 0, speed: 40, slot: [-1050, 600, 0],  weight: 0.125}
threats: []
faults: []
