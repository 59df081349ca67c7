# Simulation and controller settings of the candidate diagram (weld_robot.systems.config.SimulationConfig).
controller:                  # synchronous controller, paper Sec 2.2 Eq 9 (CLIK)
  kp: 20.0                   # 1/s, pose-error gain k_p: the torch error decays as exp(-kp t)
  kv: 20.0                   # 1/s, k_v of Eq 9b; kv = kp makes qddot_cmd the exact derivative of qdot_cmd
  period: 0.002              # s, discrete update period of the controller
  singular_threshold: 0.02   # smallest singular value of J (m or rad) below which DLS damping starts
  max_damping: 0.05          # damped-least-squares lambda at a singularity
tracking:                    # Drake InverseDynamicsController driving the plant to the command
  gains: drives              # drives: the reference diagram's loop is the structure's servo (kp_i M_ii(q_start)
                             # = (G^T diag(K_m i^2) G)_ii, kd likewise with C_m); fixed: kp, kd below
  kp: 400.0                  # 1/s^2, joint position gain (fixed; the tracking-only diagram always)
  kd: 40.0                   # 1/s, joint velocity gain (fixed)
plant_time_step: 0.001       # s, discrete MultibodyPlant step
hold: 1.0                    # s simulated after the motion ends (residual vibration window)
structure_acceleration: plant   # the reference's structure rides on the plant's own joint acceleration (its
                                # discrete step's), which holds the drives' transients; command: the CLIK's
                                # 2 ms zero-order-held acceleration command
