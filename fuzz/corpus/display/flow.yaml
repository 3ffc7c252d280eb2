display: {preset: mark2, samples: 8192, nyquist: seed}
