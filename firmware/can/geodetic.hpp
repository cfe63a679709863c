// How the SITL world maps onto DroneCAN's Fix2 (latitude, longitude, height): a local tangent
// plane at a stated origin on a spherical earth, X east, Y north, Z up,
//     latitude  = lat0 + Y / R,   longitude = lon0 + X / (R cos lat0),   height = h0 + Z
// (angles in radians here, degrees on the wire; R the WGS-84 equatorial radius). Part of the
// wire contract: the plant encodes with it and the flight task decodes with it, each with its
// own arithmetic. Over the few hundred metres of a flight the sphere's error against the
// ellipsoid does not matter: both ends use the same map.
#pragma once

namespace windhover::can {

struct GeodeticOrigin {
  double latitude_deg = 47.397742;   ///< PX4 SITL's default home (Zurich)
  double longitude_deg = 8.545594;
  double height_m = 488.0;           ///< of world Z = 0, above the ellipsoid and mean sea level
};

inline constexpr double kEarthRadius_m = 6378137.0;
inline constexpr double kPiGeodetic = 3.14159265358979323846;

}  // namespace windhover::can
