// The 3D view's camera (see camera3d.h).
#include "camera3d.h"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace aq::gui {

namespace {
constexpr float k_pi = 3.14159265358979f;
float radians(float deg) { return deg * k_pi / 180; }
}  // namespace

glm::vec3 Camera3D::eye() const {
    const float az = radians(azimuth_deg), el = radians(elevation_deg);
    return target + distance * glm::vec3(std::sin(az) * std::cos(el), std::sin(el), std::cos(az) * std::cos(el));
}

glm::mat4 Camera3D::view() const { return glm::lookAt(eye(), target, glm::vec3(0, 1, 0)); }

glm::mat4 Camera3D::projection(float aspect) const {
    return glm::perspective(radians(fov_deg), std::max(aspect, 1e-3f), 0.02f * distance, 20.0f * distance);
}

void Camera3D::fit(const Vec<3>& size) {
    target = glm::vec3(float(size.x()), float(size.y()), float(size.z())) * 0.5f;
    const float radius = 0.5f * float(size.norm());
    distance = 1.08f * radius / std::sin(0.5f * radians(fov_deg));
}

void Camera3D::orbit(float dx_px, float dy_px) {
    azimuth_deg = std::fmod(azimuth_deg - 0.4f * dx_px, 360.0f);
    elevation_deg = std::clamp(elevation_deg + 0.4f * dy_px, -89.0f, 89.0f);
}

void Camera3D::pan(float dx_px, float dy_px, float viewport_h_px) {
    // A pixel at the target's depth spans this many metres.
    const float metres = 2 * distance * std::tan(0.5f * radians(fov_deg)) / std::max(viewport_h_px, 1.0f);
    const glm::vec3 forward = glm::normalize(target - eye());
    const glm::vec3 right = glm::normalize(glm::cross(forward, glm::vec3(0, 1, 0)));
    const glm::vec3 up = glm::cross(right, forward);
    target += metres * (-dx_px * right + dy_px * up);
}

void Camera3D::zoom(float wheel_steps) { distance = std::clamp(distance * std::pow(0.88f, wheel_steps), 0.05f, 100.0f); }

bool preset_view(const std::string& name, Camera3D& camera) {
    if (name == "front") camera.azimuth_deg = 0, camera.elevation_deg = 0;
    else if (name == "side") camera.azimuth_deg = 90, camera.elevation_deg = 0;
    else if (name == "top") camera.azimuth_deg = 0, camera.elevation_deg = 89;
    else if (name == "corner") camera.azimuth_deg = 35, camera.elevation_deg = 22;
    else return false;
    return true;
}

bool parse_camera(const std::string& text, Camera3D& camera) {
    float az = 0, el = 0, dist = 0;
    char tail = 0;
    const int n = std::sscanf(text.c_str(), "%f,%f,%f%c", &az, &el, &dist, &tail);
    if (n == 2 || n == 3) {
        if (!std::isfinite(az) || !std::isfinite(el) || el < -89 || el > 89) return false;
        if (n == 3 && !(dist > 0 && std::isfinite(dist))) return false;
        camera.azimuth_deg = az;
        camera.elevation_deg = el;
        if (n == 3) camera.distance = dist;
        return true;
    }
    return false;
}

}  // namespace aq::gui
