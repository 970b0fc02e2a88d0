# Motor-neuron stimulation of every muscle, published by the spinal cord on /efferent.
# The plant applies the sample stamped t at t + the efferent conduction delay.
# Batches: n_samples samples every sample_period_s from header.stamp; row-major [sample][muscle];
# muscle order identified by layout_id (see AfferentSignals).

std_msgs/Header header
string layout_id
float64 sample_period_s
uint32 n_samples
float64[] stimulation                  # in [0.001, 1] (dimensionless)
