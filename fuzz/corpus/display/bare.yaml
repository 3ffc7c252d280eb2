samples: 4096
scanplanes: 8
falloff: none
