"""What is true around the Host: the affordance indicators and the opponents sensor."""
