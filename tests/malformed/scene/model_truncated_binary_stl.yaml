objects:
  - model: ../models/truncated_binary.stl
