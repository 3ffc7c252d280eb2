objects:
  - model: {shape: cube}
    up_axis: z
