"""The Host's route as one carriageway: SUMO nets and routes, building a Road, its queries."""
