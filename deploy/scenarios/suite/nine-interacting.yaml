# Where the threats interact: nine UAVs in three roles (three reconnaissance,
# three radar jammers, three missile jammers) cross two radars whose ranges
# overlap and a missile site's cone, between low peaks, on a 1.5 km radio.
# Every jammer's position sets what the others are exposed to, the radio
# binds the backbone, and the peaks keep the formation from flying wide.
name: nine-interacting
time:    {dt: 1.0, duration: 300, horizon: 20}
limits:  {v_min: 15, v_max: 80, dv_max: 5, yaw_rate_max_deg: 2, climb_rate_max: 10}
safety:  {d_min: 60, comm_range: 1500, link_margin: 300, terrain_clearance: 100}
solver:  {max_iter: 100, tol: 0.01}
energy:  {c1: 9.26e-4, c2: 2250}
leader:  {position: [0, 0, 1500], velocity: [40, 0, 0]}
uavs:
  - {id: 1, role: reconnaissance, position: [0, 0, 1500],       heading_deg: 0, speed: 40, slot: [0, 0, 0],       weight: 0.15}
  - {id: 2, role: reconnaissance, position: [-300, 500, 1500],  heading_deg: 0, speed: 40, slot: [-300, 500, 0],  weight: 0.12}
  - {id: 3, role: reconnaissance, position: [-300, -500, 1500], heading_deg: 0, speed: 40, slot: [-300, -500, 0], weight: 0.12}
  - {id: 4, role: radar_jammer,   position: [-600, 0, 1400],    heading_deg: 0, speed: 40, slot: [-600, 0, -100], weight: 0.1, target: radar-1}
  - {id: 5, role: radar_jammer,   position: [-600, 700, 1500],  heading_deg: 0, speed: 40, slot: [-600, 700, 0],  weight: 0.1, target: radar-2}
  - {id: 6, role: radar_jammer,   position: [-600, -700, 1500], heading_deg: 0, speed: 40, slot: [-600, -700, 0], weight: 0.1, target: radar-1}
  - {id: 7, role: missile_jammer, position: [-900, 300, 1600],  heading_deg: 0, speed: 40, slot: [-900, 300, 100],  weight: 0.1, target: missile-1}
  - {id: 8, role: missile_jammer, position: [-900, -300, 1600], heading_deg: 0, speed: 40, slot: [-900, -300, 100], weight: 0.1, target: missile-1}
  - {id: 9, role: missile_jammer, position: [-1200, 0, 1500],   heading_deg: 0, speed: 40, slot: [-1200, 0, 0],     weight: 0.11, target: missile-1}
threats:
  - {id: radar-1,   type: radar,   position: [4000, 2500, 0],  range: 5000, jammed_range: 1500, appear_at: 0}
  - {id: radar-2,   type: radar,   position: [6000, -2500, 0], range: 5000, jammed_range: 1500, appear_at: 40}
  - {id: missile-1, type: missile, position: [9000, 0, 0],     range: 7000, aperture_deg: 12, appear_at: 60}
  - {id: peak-1,    type: mountain, center: [3500, -1800], radius: 600, sides: 6, height: 1300}
  - {id: peak-2,    type: mountain, center: [5500, 1800],  radius: 600, sides: 5, height: 1300}
  - {id: peak-3,    type: mountain, center: [8000, -1500], radius: 500, sides: 6, height: 1200}
faults: []
