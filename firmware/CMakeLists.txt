# Firmware: placeholder until the firmware issue lands.
