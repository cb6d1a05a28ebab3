#include "capsule/studies/stability_json.hpp"
