# Host library and CLI: placeholder until the simulator issue lands.
