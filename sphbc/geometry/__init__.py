"""Walls as polylines of straight segments and circular arcs with their normals
(:mod:`.walls`, :mod:`.arcs`; every name re-exported here as ``sphbc.geometry``) and the
wall-particle lattice some schemes fill the solid with (:mod:`.wall_particles`)."""
from .arcs import Arc
from .walls import (CONCAVE, STRAIGHT, CONVEX, Wall, frame, tank, rectangle, sample_walls,
    segment_stations, unique_points, distance_to_walls, nearest_normals,
    tank_with_floor_obstacles, inside_polygon, inside_obstacles, cylinder, round_tank, piece_foot)

__all__ = ["CONCAVE", "STRAIGHT", "CONVEX", "Wall", "frame", "tank", "rectangle", "sample_walls", "segment_stations", "unique_points", "distance_to_walls", "nearest_normals", "tank_with_floor_obstacles", "inside_polygon", "inside_obstacles", "Arc", "cylinder", "round_tank", "piece_foot"]
