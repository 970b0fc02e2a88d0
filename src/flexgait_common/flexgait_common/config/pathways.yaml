# Every signal pathway between the nodes of flexgait and its one-way conduction delay.
# The one table: docs/DELAYS.md is generated from it (`flexgait delays --markdown`), the ROS nodes
# expose the values as parameters, and the in-process runner uses the same numbers.
#
# A sample stamped t (the simulated time its signal was generated) takes effect at the receiver
# at exactly t + delay. All delays are whole control ticks (tick_s), and none is zero.
#
# Sources: the original model's delays (delays.short
# 2.5 ms, mid 5 ms, long 10 ms, longloop 30 ms, from nms3D_cInit.m and the Simulink model, itself
# after Song & Geyer 2015). The original applies each transport delay once between sensor and motor
# neuron, has no efferent delay, and none at all on the stretch reflex's and FMCH's inputs (only
# low-pass filters). Here the efferent link has none either: the plant applies at tick k the
# stimulation the cord computed for tick k, which is causal because every input of the cord is at
# least one tick old. A reflex loop is its afferent delay alone: force feedback hip 2.5 ms, knee
# 5 ms, ankle 10 ms, as the original; spindles, joints and the trunk orientation (no transport
# delay in the original) two ticks, the shortest loop that lets the plant step two ticks per
# batch in the node graph (one tick would make the graph run in lockstep); the trunk roll's
# 15 + 2.5 ms and its rate's 2.5 ms inside the cord (cord_delays_s). The planner's loop is
# ascending + descending, two ticks (the original: none).

tick_s: 0.0005

muscle_group:            # which joint a muscle's reflex belongs to (Geyer & Herr 2010; section 4.2)
  HAB: hip
  HAD: hip
  HFL: hip
  GLU: hip
  HAM: hip
  RF: hip
  VAS: knee
  BFSH: knee
  GAS: ankle
  SOL: ankle
  TA: ankle
joint_group:
  hip_flex: hip
  hip_abd: hip
  knee: knee
  ankle: ankle

pathways:
  efferent:
    from: spinal_cord
    to: plant
    topic: /efferent
    message: flexgait_msgs/MuscleStimulation
    delay_s: 0.0
    source: "alpha motor neuron to muscle; the original has none, nor has this link (the cord's inputs are a tick old or more)"
  afferent:
    from: plant
    to: spinal_cord
    topic: /afferent
    message: flexgait_msgs/AfferentSignals
    # muscle spindle / Golgi tendon organ and joint signals, by the group of the muscle or joint
    delay_s: {hip: 0.0025, knee: 0.005, ankle: 0.01}
    spindle_delay_s: 0.001
    joint_delay_s: 0.001
    trunk_delay_s: 0.001
    source: "force feedback: delays.short/mid/long (2.5/5/10 ms) sensor-to-motor-neuron loops; spindles, joints and trunk orientation: no transport delay in the original, two ticks, the node graph's shortest batch (the trunk roll's delays are the cord's own, cord_delays_s)"
  ascending:
    from: plant
    to: supraspinal
    topic: /afferent
    message: flexgait_msgs/AfferentSignals
    delay_s: 0.0005
    source: "the original model has no transport delay here (its balance, minimal-jerk replanning and inverse models read current signals; its 10 ms filters, kept in the planner, stand in); one tick is the least a link can take"
  descending:
    from: supraspinal
    to: spinal_cord
    topic: /descending
    message: flexgait_msgs/DescendingCommand
    delay_s: 0.0005
    source: "the original model has no descending delay; one tick is the least a link can take"
  gait_command:
    from: operator
    to: supraspinal
    topic: /gait_command
    message: flexgait_msgs/GaitCommand
    delay_s: 0.0
    source: "not a neural pathway: applied at the planner's next tick and stamped with that tick's simulated time"

# Transport delays the original applies inside the spinal layer to signals that reach the cord by
# a one-tick afferent link (spindle l_ce, trunk orientation), measured from the signal's generation;
# the cord delays each by this minus its link. Like the original's transport delays they output 0
# until the delay has elapsed.
cord_delays_s:
  bfsh_length: 0.005        # knee overextension's BFSH fibre length (delays.mid; section 4.2)
  trunk_roll: 0.0175        # lateral balance: roll delayed longloop/2 = 15 ms, then delays.short (4.2, 4.5)
  trunk_roll_rate: 0.0025   # its rate: a 15 ms filtered derivative of the undelayed roll, then delays.short
