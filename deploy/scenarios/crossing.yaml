# Converging and crossing UAVs: UAVs 2 and 3 start on the wrong sides of the
# formation and must swap (their slots are mirrored), UAV 4 closes in from
# behind on UAV 1's track; d_min = 100 m, so separation binds while they
# cross. No threats: the coupling is the whole problem.
name: crossing
time:    {dt: 1.0, duration: 120, horizon: 20}
limits:  {v_min: 15, v_max: 80, dv_max: 5, yaw_rate_max_deg: 2, climb_rate_max: 10}
safety:  {d_min: 100, comm_range: 10000, link_margin: 500, terrain_clearance: 100}
solver:  {max_iter: 100, tol: 0.01}
energy:  {c1: 9.26e-4, c2: 2250}
leader:  {position: [0, 0, 1500], velocity: [40, 0, 0]}
uavs:
  - {id: 1, role: reconnaissance, position: [0, 0, 1500],       heading_deg: 0, speed: 40, slot: [0, 0, 0],      weight: 0.25}
  - {id: 2, role: reconnaissance, position: [-300, 400, 1500],  heading_deg: 0, speed: 40, slot: [-300, -400, 0], weight: 0.25}
  - {id: 3, role: reconnaissance, position: [-300, -400, 1500], heading_deg: 0, speed: 40, slot: [-300, 400, 0],  weight: 0.25}
  - {id: 4, role: reconnaissance, position: [-900, 0, 1500],    heading_deg: 0, speed: 40, slot: [-150, 0, 0],    weight: 0.25}
threats: []
faults: []
