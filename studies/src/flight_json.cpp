#include "capsule/studies/flight_json.hpp"
