"""Planning the four-sided structure's build (§3.1: "building a four-sided structure by stacking
beams ... Robots return to storage and repeat the process"): the supervisor's belief of the site
(site_map), the team's footprint (footprint), the build order and each beam's target (order), the
routes between the storage and the walls as team motions (route) and their clearances (clearance).

Frame: the world's, x toward the structure from the storage, y left, z up; a team pose is its
centre (the grasp points' midpoint, the carried beam's centre) and its heading (the rovers' +x),
counter-clockwise positive. Metres and radians.
"""
