"""The single-beam mission of §3 (storage -> grasp -> transport -> align -> place -> verify) over
the executive's LCM interface, and the failure kinds of §4.2."""
