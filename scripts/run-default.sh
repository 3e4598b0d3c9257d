#!/usr/bin/env bash
# The README's first command: set up, build, and run the default job.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/setup.sh"
irk_install_packages
irk_build
# Default job, part 1: the project's 7-joint arm, its joints, links and collision elements, the tip pose
# and Jacobian at a sample configuration.
"$IRK_BUILD_DIR/apps/irk" inspect "$IRK_ROOT/robots/irk7/irk7.urdf" \
  --limits "$IRK_ROOT/robots/irk7/joint_limits.yaml" --tip irk7_tool0 \
  --q 0.3,-0.6,0.2,1.4,-0.3,0.8,0.1 --jacobian
# And a spatial scenario with a moving obstacle: irk against the plain QP and damped least squares;
# the figures go to build/runs/irk7_moving_sphere/plots (the last line printed says so).
exec "$IRK_BUILD_DIR/apps/irk" run "$IRK_ROOT/data/scenarios/irk7_moving_sphere.yaml" \
  -o "$IRK_BUILD_DIR/runs/irk7_moving_sphere" --force
