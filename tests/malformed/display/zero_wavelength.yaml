display:
  wavelength_nm: 0
