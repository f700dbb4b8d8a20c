# Host simulator: plant, scenarios, reference controller, wmm-sim (issue 3).
