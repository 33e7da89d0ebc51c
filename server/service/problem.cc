#include "server/service/problem.h"

#include <exception>

#include "core/common/deadline.h"
#include "core/common/errors.h"

namespace quadgrasp::server {

MeshNotFound::MeshNotFound(const std::string& mesh_id)
    : std::runtime_error(
          "mesh " + mesh_id +
          " is not in the server's cache (never sent, evicted or deleted): send the mesh itself "
          "(`mesh` in a JSON body, or the file as the body)") {}

const char* status_title(int status) {
  switch (status) {
    case 400:
      return "Bad Request";
    case 401:
      return "Unauthorized";
    case 403:
      return "Forbidden";
    case 404:
      return "Not Found";
    case 405:
      return "Method Not Allowed";
    case 408:
      return "Request Timeout";
    case 411:
      return "Length Required";
    case 413:
      return "Content Too Large";
    case 414:
      return "URI Too Long";
    case 415:
      return "Unsupported Media Type";
    case 416:
      return "Range Not Satisfiable";
    case 422:
      return "Unprocessable Content";
    case 431:
      return "Request Header Fields Too Large";
    case 500:
      return "Internal Server Error";
    case 501:
      return "Not Implemented";
    case 503:
      return "Service Unavailable";
    case 504:
      return "Gateway Timeout";
    default:
      return status < 500 ? "Client Error" : "Server Error";
  }
}

namespace {

const char* slug(int status) {
  switch (status) {
    case 400:
      return "bad-request";
    case 401:
      return "unauthorized";
    case 404:
      return "not-found";
    case 405:
      return "method-not-allowed";
    case 408:
      return "request-timeout";
    case 413:
      return "too-large";
    case 414:
      return "uri-too-long";
    case 415:
      return "unsupported-media-type";
    case 422:
      return "unprocessable-mesh";
    case 503:
      return "overloaded";
    case 504:
      return "deadline-exceeded";
    default:
      return status < 500 ? "client-error" : "internal-error";
  }
}

int status_of(InputErrorKind kind) {
  switch (kind) {
    case InputErrorKind::malformed:
      return 422;
    case InputErrorKind::unsupported_format:
      return 415;
    case InputErrorKind::too_large:
      return 413;
    case InputErrorKind::invalid_argument:
      return 400;
  }
  return 400;
}

}  // namespace

Problem problem_from_current_exception() {
  try {
    throw;
  } catch (const HttpError& e) {
    return {e.status(), e.what(), e.headers(), {}};
  } catch (const InputError& e) {
    return {status_of(e.kind()), e.what(), {}, {}};
  } catch (const MeshNotFound& e) {
    return {404, e.what(), {}, {}};
  } catch (const Overloaded& e) {
    return {503, e.what(), {{"Retry-After", std::to_string(e.retry_after_seconds())}}, {}};
  } catch (const DeadlineExceeded& e) {
    return {504, std::string(e.what()) + " (see --timeout)", {}, {}};
  } catch (const std::bad_alloc&) {
    return {503,
            "the server ran out of memory for this request; try a smaller mesh or later",
            {{"Retry-After", "5"}},
            "std::bad_alloc"};
  } catch (const std::exception& e) {
    return {500, "internal error", {}, e.what()};
  } catch (...) {
    return {500, "internal error", {}, "unknown exception"};
  }
}

api::Json problem_json(const Problem& p, const std::string& request_id) {
  return {{"type", std::string("urn:quadgrasp:problem:") + slug(p.status)},
          {"title", status_title(p.status)},
          {"status", p.status},
          {"detail", p.detail},
          {"request_id", request_id}};
}

}  // namespace quadgrasp::server
