# Generated from idl/formation.idl (struct formation::msg::Threat) by idl/ros2/idl-to-msg.cjs: edit the IDL, not this file.
# The threat map as the ground station holds it: one instance per threat,
# the latest sample replaces the previous (windows included), so a late
# joiner gets the whole map from the transient-local history.
# The key is (mission, order): another mission's samples, refused on
# arrival, never share an instance with this mission's, so a flood of
# them cannot push this mission's slot out of a reader's history.
uint64 mission  # the DDS key
string<=64 id
string<=16 kind  # radar, missile, mountain
Vec3 position  # radar / missile site; mountain centre (z unused)
float64 range
float64 jammed_range
float64 aperture_deg
float64 radius
int32 sides
float64 rotation_deg
float64 height
float64 appear_at  # active on [appear_at, disappear_at) of simulated time
float64 disappear_at
bool active  # active at the time it was published
# Position in the ground station's list (problem rows follow it), and the
# sample's key: a revision's threats are slots 0 .. map_size − 1, so the
# topic holds at most as many instances as the largest map (256), however
# many threats come and go over a mission.
int32 order  # the DDS key
int32 revision  # the ground station's map revision this sample belongs to
int32 map_size  # threats in that revision: it is complete when all have arrived
