// `kinsweep serve MODEL`: a local web page showing the robot and its swept volumes for a state
// set by sliders, and the camera labelling of Sec. IV (Fig. 5) for overlays. The HTTP layer
// only: the API is ServeApi (serve_api.hpp), the page is web/ (docs/web.md).
#include <cstdio>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "common.hpp"
#include "kinsweep/core/error.hpp"
#include "registry.hpp"
#include "serve_api.hpp"
#include "serve_assets.hpp"

// Last: httplib.h pulls in <resolv.h>, whose macro _res breaks Eigen headers included after it.
#include <httplib.h>

namespace kinsweep::cli {
namespace {

using json = nlohmann::json;

struct ServeCommand {
  ModelOptions model;
  ServeOptions serve;
  int port = 8080;
  std::string web_root;  ///< serve the page from this directory instead (page development)
};

void reply_json(httplib::Response& res, const json& body, int status = 200) {
  res.status = status;
  res.set_header("Cache-Control", "no-store");
  res.set_content(body.dump(), "application/json");
}

json parse_body(const httplib::Request& req) {
  try {
    return json::parse(req.body);
  } catch (const json::parse_error& e) {
    throw Error(std::string("request body is not valid JSON: ") + e.what());
  }
}

/// Runs a handler; a malformed request is a 400 with the message, anything else a 500. The
/// server never dies of a request.
template <class Handler>
void answer(httplib::Response& res, Handler&& handler) {
  try {
    handler();
  } catch (const Error& e) {
    reply_json(res, {{"error", e.what()}}, 400);
  } catch (const json::exception& e) {
    reply_json(res, {{"error", std::string("malformed request: ") + e.what()}}, 400);
  } catch (const std::exception& e) {
    reply_json(res, {{"error", std::string("internal error: ") + e.what()}}, 500);
  }
}

int run_serve(const ServeCommand& command) {
  require(command.port >= 0 && command.port <= 65535, "--port " + std::to_string(command.port) + ": not a port");
  ServeOptions serve = command.serve;
  Model model = load(command.model, &serve.home);  // before `serve` is copied into the api
  ServeApi api(std::move(model), serve);

  httplib::Server server;
  server.set_payload_max_length(16u << 20);
  server.Get("/api/model", [&](const httplib::Request&, httplib::Response& res) {
    answer(res, [&] { reply_json(res, api.model_info()); });
  });
  server.Post("/api/sweep", [&](const httplib::Request& req, httplib::Response& res) {
    answer(res, [&] { reply_json(res, api.sweep(parse_body(req))); });
  });
  server.Post("/api/calibrate", [&](const httplib::Request& req, httplib::Response& res) {
    answer(res, [&] { reply_json(res, api.calibrate(parse_body(req))); });
  });
  server.Post("/api/overlay", [&](const httplib::Request& req, httplib::Response& res) {
    answer(res, [&] {
      const std::vector<unsigned char> png = api.overlay_png(parse_body(req));
      res.set_header("Cache-Control", "no-store");
      res.set_content(reinterpret_cast<const char*>(png.data()), png.size(), "image/png");
    });
  });
  server.Get("/api/image", [&](const httplib::Request&, httplib::Response& res) {
    answer(res, [&] {
      if (!api.has_image()) return reply_json(res, {{"error", "no camera image (start with --image)"}}, 404);
      res.set_content(api.image_bytes(), api.image_mime());
    });
  });
  server.Get("/api/cloud", [&](const httplib::Request&, httplib::Response& res) {
    answer(res, [&] {
      if (!api.has_cloud()) return reply_json(res, {{"error", "no cloud (start with --cloud or --depth)"}}, 404);
      res.set_header("Cache-Control", "no-store");
      res.set_content(api.cloud_bytes(), "application/octet-stream");
    });
  });
  server.Get("/api/labels", [&](const httplib::Request&, httplib::Response& res) {
    answer(res, [&] { reply_json(res, api.labels()); });
  });
  server.Post("/api/labels", [&](const httplib::Request& req, httplib::Response& res) {
    answer(res, [&] {
      api.save_labels(parse_body(req));
      reply_json(res, {{"saved", true}});
    });
  });
  server.Get("/api/.*", [&](const httplib::Request& req, httplib::Response& res) {
    reply_json(res, {{"error", "no such endpoint: " + req.path}}, 404);
  });

  if (!command.web_root.empty()) {
    require(server.set_mount_point("/", command.web_root), "--web-root " + command.web_root + ": not a directory");
  } else {
    server.Get("/.*", [&](const httplib::Request& req, httplib::Response& res) {
      const std::string path = req.path == "/" ? "/index.html" : req.path;
      for (const WebAsset& asset : web_assets()) {
        if (path == asset.path) {
          res.set_content(reinterpret_cast<const char*>(asset.data), asset.size, asset.mime);
          return;
        }
      }
      res.status = 404;
      res.set_content("not found: " + req.path, "text/plain");
    });
  }

  // Local only: the page can read the image and write the labels file.
  const std::string host = "127.0.0.1";
  int port = command.port;
  if (port == 0) {
    port = server.bind_to_any_port(host);
    require(port > 0, "serve: cannot bind a free port on " + host);
  } else {
    require(server.bind_to_port(host, port), "serve: cannot bind " + host + ":" + std::to_string(port) +
                                                 " (in use? try --port 0)");
  }
  std::printf("serving http://%s:%d/\n", host.c_str(), port);
  std::fflush(stdout);
  return server.listen_after_bind() ? kSafe : kFailure;
}

const RegisterCommand reg{[](CLI::App& app) {
  auto command = std::make_shared<ServeCommand>();
  CLI::App* sub = app.add_subcommand(
      "serve", "Web page on 127.0.0.1: swept volumes for a state set by sliders, and camera labelling for overlays");
  add_model_options(*sub, command->model);
  sub->add_option("--image", command->serve.image, "Camera image to label and overlay (.png or .jpg)");
  sub->add_option("--camera", command->serve.camera, "CAMERA.json: intrinsics and a starting pose");
  sub->add_option("--labels", command->serve.labels, "LABELS.json the page loads and saves");
  sub->add_option("--port", command->port, "TCP port (0: a free one; the URL is printed)");
  sub->add_option("--segments", command->serve.segments, "Mesh segments per circle sent to the page");
  add_cloud_view_options(*sub, command->serve.cloud);
  sub->add_option("--max-cloud-points", command->serve.max_cloud_points, "Most cloud points sent to the page (default 100000)");
  sub->add_option("--web-root", command->web_root, "Serve the page from this directory (page development)");
  return std::pair<CLI::App*, CommandRunner>{sub, [command] { return run_serve(*command); }};
}};

}  // namespace
}  // namespace kinsweep::cli
