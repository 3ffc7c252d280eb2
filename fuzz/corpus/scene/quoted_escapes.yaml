display: {scanplanes: '''''''''''''}
objects:
  - name: 'bob''s cube'
    model: {shape: 'cu''be'}
    '''''''': 1
