display:
  samples: "1024"
