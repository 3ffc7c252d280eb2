%YAML 1.2
%TAG ! tag:x,2000:
---
display:
  samples: 2048
...
