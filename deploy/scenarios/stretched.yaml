# A line abreast whose slots (1 km apart) are wider than its radio allows
# (R_comm 1000 m, margin 100 m: backbone links at most 900 m): the link rows
# bind at every step, and the formation settles on the compromise between
# tracking its slots and keeping its chain connected.
name: stretched
time:    {dt: 1.0, duration: 120, horizon: 20}
limits:  {v_min: 15, v_max: 80, dv_max: 5, yaw_rate_max_deg: 2, climb_rate_max: 10}
safety:  {d_min: 40, comm_range: 1000, link_margin: 100, terrain_clearance: 100}
solver:  {max_iter: 100, tol: 0.01}
energy:  {c1: 9.26e-4, c2: 2250}
leader:  {position: [0, 0, 1500], velocity: [40, 0, 0]}
uavs:
  - {id: 1, role: reconnaissance, position: [0, 0, 1500],     heading_deg: 0, speed: 40, slot: [0, 0, 0],     weight: 0.2}
  - {id: 2, role: reconnaissance, position: [0, 600, 1500],   heading_deg: 0, speed: 40, slot: [0, 1000, 0],  weight: 0.2}
  - {id: 3, role: reconnaissance, position: [0, -600, 1500],  heading_deg: 0, speed: 40, slot: [0, -1000, 0], weight: 0.2}
  - {id: 4, role: reconnaissance, position: [0, 1200, 1500],  heading_deg: 0, speed: 40, slot: [0, 2000, 0],  weight: 0.2}
  - {id: 5, role: reconnaissance, position: [0, -1200, 1500], heading_deg: 0, speed: 40, slot: [0, -2000, 0], weight: 0.2}
threats: []
faults: []
