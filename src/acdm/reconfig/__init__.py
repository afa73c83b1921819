"""Reconfiguration: from the robot on the bench to the robot the next task needs."""
