"""The live link: a Foxglove WebSocket bridge from the running graph and the gait picker page.

``bridge_node`` is the ROS 2 node (``flexgait graph up --live``); ``commands`` (a client's gait
request), ``convert`` (ROS messages as JSON) and ``scene`` (the 3D scene) are ROS-free;
``page`` serves ``picker.html``. docs/LIVE.md says what is sent and how to use it.
"""
