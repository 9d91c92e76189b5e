"""The rostests' reference gait: the limit cycle (Newton fixed point) of the uniform model's URDF at
k = 6, the law on the true phase, as walker_gait_reference prints it (walker_sim's gait library;
the values of `walker_analysis limit-cycle --k 6 --theta3 true --urdf ... --json`)."""
import json
import os
import subprocess

import rospkg


def uniform_k6():
    urdf = os.path.join(rospkg.RosPack().get_path('walker_description'), 'urdf', 'walker_uniform.urdf')
    out = subprocess.run(['rosrun', 'walker_sim', 'walker_gait_reference', '--k', '6', '--theta3', 'true',
                          '--urdf', urdf], stdout=subprocess.PIPE, timeout=60, check=True).stdout
    return json.loads(out)
