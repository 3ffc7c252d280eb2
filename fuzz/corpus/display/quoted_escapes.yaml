display:
  samples: ''''''''''''
  ? 'fall''off'
  : 'none'
  falloff: 'in''verse
    _r'
  nyquist: {a: '''', ''''''''''''''': b}
