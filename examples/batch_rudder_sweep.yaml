# Batch matrix: both DTMB 5512 hull sets and the Mariner, 35° turning circles at five rudder angles, nominal
# and with Nr' 10 % stronger. All runs of a ship share one array integration.
ships: [dtmb5512, dtmb5512_efd, mariner]
manoeuvres: [turning_circle_35_stbd]
overrides:
  rudder_deg: [5, 10, 20, 30, 35]
  derivatives:
    - {}
    - {Nr: {scale: 1.1}}
