# A discrete event of the hybrid walking model (simulator -> anyone), published when it happens.
# Angles follow the paper (docs/conventions.md); see WalkerState.msg.
#
# header.stamp: simulation time of the event. header.frame_id: "world".
Header header

uint8 KNEE_STRIKE=0         # swing knee reached its stopper: phase 1 -> phase 2 (impact)
uint8 HEEL_STRIKE=1         # swing foot touched the floor: legs swap roles (impact)
uint8 SCUFF=2               # swing foot touched the floor during phase 1 (the walker falls)
uint8 FALL_FORWARD=3        # the walker fell forward (toward +x, the walking direction)
uint8 FALL_BACKWARD=4       # the walker fell backward (toward -x)
uint8 STANCE_KNEE_UNLOAD=5  # the stance knee's stopper torque changed sign: it would bend
uint8 STANCE_KNEE_RELOAD=6  # the stance knee's stopper is loaded again
uint8 SWING_KNEE_UNLOAD=7   # in phase 2, the locked swing knee's stopper torque changed sign
uint8 FOOT_DID_NOT_LIFT=8   # at heel strike, the trailing foot's velocity did not point up
uint8 STEP_TIMEOUT=9        # a step took longer than the simulator's limit
uint8 SWING_KNEE_RELOAD=10  # in phase 2, the locked swing knee's stopper is loaded again
uint8 INTEGRATION_FAILED=11 # the integrated state left what the model can integrate (non-finite,
                            # absurd rates or energy): the walker stops there, like a fall

uint8 type                  # one of the constants above
uint8 stance_leg            # WalkerState.LEG_INNER or LEG_OUTER: stance leg BEFORE the event
uint32 step_index           # WalkerState.step_index before the event

# HEEL_STRIKE: distance along the floor from the old to the new stance foot, m; else 0.
float64 step_length_m
# HEEL_STRIKE: time since the previous heel strike (or the reset), s; else 0.
float64 step_duration_s

# The paper's absolute angles at the event, rad: [theta1, theta2, theta3] in the coordinates
# before the event.
float64[3] theta_rad
# [theta1_dot, theta2_dot, theta3_dot] just before and just after the event, rad/s. For
# HEEL_STRIKE, omega_after_radps is in the new coordinates (the legs swapped); for events
# without an impact the two are equal.
float64[3] omega_before_radps
float64[3] omega_after_radps

# Kinetic energy lost in the event's impact, J (>= 0; 0 without an impact).
float64 energy_lost_j

# Human-readable detail, e.g. which check failed and by how much.
string description
