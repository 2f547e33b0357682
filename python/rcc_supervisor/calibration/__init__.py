"""The camera-to-arm calibration (§3.1): each rover shows a beam end held in its gripper to its own
cameras in several arm poses and fits the rigid correction `calib_*` (camera_arm.py, the estimate;
rig.py, the simulated rover that shows it; store.py, the file the mission reads)."""
