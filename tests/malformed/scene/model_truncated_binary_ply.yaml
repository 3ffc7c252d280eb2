objects:
  - model: ../models/truncated_binary.ply
