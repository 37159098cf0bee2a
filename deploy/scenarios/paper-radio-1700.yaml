# The paper mission with a 1.7 km radio (150 m margin): backbone links bind hard.
# The seed paper's §5 mission (Tables 1 and 2) with the interpretations of
# docs/model.md:
#  - positions are metres (the tables' "km" heading is wrong);
#  - Table 1 has negative altitudes: every altitude is lifted by 1500 m, so
#    V1..V6 start at 2000, 1000, 500, 3000, 1500, 2500 m, above all terrain;
#  - velocity column = v_max 80, v_min 15, |Δv| <= 5 m/s per step; yaw ±2°
#    is the heading-rate limit per second;
#  - roles as Table 1 (two of each; the text's "three radar interference"
#    disagrees with the table); V3/V4 jam radar 1/2, V5/V6 shield missile 1/2;
#  - slots are the start offsets from V1, whose slot is the virtual leader;
#  - radar burn-through range, missile engagement range and the mountains'
#    footprints are not in the paper: chosen here, stated below.
# The leader flies east along y = 0 at 40 m/s, through the radars' cover,
# both missile sites' engagement range and past two mountains, so terrain,
# radar and missile constraints are all active at some point.
name: paper-radio-1700
time:    {dt: 1.0, duration: 200, horizon: 20}
limits:  {v_min: 15, v_max: 80, dv_max: 5, yaw_rate_max_deg: 2, climb_rate_max: 10}
safety:  {d_min: 40, comm_range: 1700, link_margin: 150, terrain_clearance: 100}
solver:  {max_iter: 100, tol: 0.01}
energy:  {c1: 9.26e-4, c2: 2250}
leader:  {position: [0, 0, 2000], velocity: [40, 0, 0]}
uavs:
  - {id: 1, role: reconnaissance, position: [0, 0, 2000],         heading_deg: 0, speed: 40, slot: [0, 0, 0],             weight: 0.2}
  - {id: 2, role: reconnaissance, position: [-500, -1500, 1000],  heading_deg: 0, speed: 40, slot: [-500, -1500, -1000],  weight: 0.2}
  - {id: 3, role: radar_jammer,   position: [-500, 0, 500],       heading_deg: 0, speed: 40, slot: [-500, 0, -1500],      weight: 0.15, target: radar-1}
  - {id: 4, role: radar_jammer,   position: [-500, 500, 3000],    heading_deg: 0, speed: 40, slot: [-500, 500, 1000],     weight: 0.15, target: radar-2}
  - {id: 5, role: missile_jammer, position: [-1000, -1000, 1500], heading_deg: 0, speed: 40, slot: [-1000, -1000, -500],  weight: 0.15, target: missile-1}
  - {id: 6, role: missile_jammer, position: [-1000, -1000, 2500], heading_deg: 0, speed: 40, slot: [-1000, -1000, 500],   weight: 0.15, target: missile-2}
threats:
  - {id: radar-1,   type: radar,   position: [500, 3000, 0],  range: 5000, jammed_range: 1500, appear_at: 0}
  - {id: radar-2,   type: radar,   position: [1000, 3500, 0], range: 5000, jammed_range: 1500, appear_at: 30}
  - {id: missile-1, type: missile, position: [4000, 0, 0],    range: 6000, aperture_deg: 10}
  - {id: missile-2, type: missile, position: [5000, 0, 0],    range: 6000, aperture_deg: 10, appear_at: 60}
  - {id: ridge-1,   type: mountain, center: [4000, -1500], radius: 700, sides: 6, height: 1000}
  - {id: hill-2,    type: mountain, center: [6500, 0],     radius: 500, sides: 5, height: 700}
faults: []
