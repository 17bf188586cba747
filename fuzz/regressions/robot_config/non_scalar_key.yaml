limits: {{max_v_mps: 1}: 0.4}
