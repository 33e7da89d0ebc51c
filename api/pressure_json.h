// A pad's pressure field in an answer (issue 13: "include": ["pressure"] on plan and
// score): each returned contact gains
//   pressure {origin[3], x_axis[3], y_axis[3], z_axis[3] (the pad frame at the first
//             touch, object frame, metres), y0, z0, dy, dz, ny, nz (the grid of cells:
//             cell (iy, iz) is centred at origin + (y0 + (iy + ½)·dy)·y_axis
//             + (z0 + (iz + ½)·dz)·z_axis), values[ny·nz] (each cell's mean of
//             max(0, δ − h), row iz after row iz − 1: the Winkler pressure per unit pad
//             stiffness, metres; Σ values·dy·dz = force_integral), force_integral (m³,
//             the contact's), regions}
// core/planning/pressure_fields.h says what the field is; a few hundred cells a pad.
#pragma once

#include <array>

#include "api/json_geometry.h"
#include "core/planning/pressure_fields.h"

namespace quadgrasp::api {

Json pressure_json(const PadPressureField& field);

// Sets grasp["contacts"][i]["pressure"] for both pads of a grasp_json() answer.
void put_pressure_fields(Json& grasp, const std::array<PadPressureField, 2>& fields);

// The fields of every grasp of a plan answer (answer["grasps"][k] for grasps[k]),
// computed on the pool; of a score answer's grasp when it holds (`held`). The server and
// the command line alike.
void put_plan_pressure(Json& answer, const PlanningContext& context,
                       const std::vector<Grasp>& grasps, const GripperParams& gripper,
                       ThreadPool* pool);
void put_score_pressure(Json& answer, const PlanningContext& context, const Grasp& grasp, bool held,
                        const GripperParams& gripper);

}  // namespace quadgrasp::api
