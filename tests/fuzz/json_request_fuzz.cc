// The JSON request parsers on arbitrary text: the body parser with its limits, then the
// segment, plan or score request, or a gripper, a scene, a pose, a grasp (the first byte
// says which). Each refuses with InputError (a 4xx) or returns; nothing else escapes.
#include <cstdint>
#include <string_view>

#include "api/json_limits.h"
#include "api/request_json.h"
#include "api/scene_json.h"
#include "api/service_request.h"
#include "core/common/errors.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace quadgrasp;
  if (size < 1) return 0;
  const std::string_view text(reinterpret_cast<const char*>(data) + 1, size - 1);
  try {
    const api::Json body = api::parse_request_json(text);
    switch (data[0] % 7) {
      case 0:
        api::parse_segment_request(body);
        break;
      case 1:
        api::parse_plan_request(body);
        break;
      case 2:
        api::parse_score_request(body);
        break;
      case 3:
        api::parse_gripper(body);
        break;
      case 4:
        api::parse_scene(
            body.is_object() && body.contains("obstacles") ? body["obstacles"] : body,
            body.is_object() && body.contains("object_pose") ? body["object_pose"] : api::Json());
        break;
      case 5:
        api::parse_pose(body, "pose");
        break;
      default:
        api::parse_grasp(body);
        break;
    }
  } catch (const InputError&) {
  }
  return 0;
}
