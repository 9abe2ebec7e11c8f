// The 3D view's orbiting camera (GLM), free of GL so that tests drive it headless: orbit with
// the left button, pan with the right or middle, zoom with the wheel, Fit and preset views, and
// the matrices the shaders use. Angles follow sim3d/mesh_picture.h: the eye sits at azimuth az
// about y (from +z towards +x) and elevation el above the horizon.
#pragma once
#include "types.h"

#include <glm/glm.hpp>

#include <string>

namespace aq::gui {

struct Camera3D {
    float azimuth_deg = 35, elevation_deg = 22;
    float distance = 2.5f;             // eye to target, metres
    glm::vec3 target{0.5f};            // the point the camera orbits
    float fov_deg = 35;                // vertical field of view

    glm::vec3 eye() const;
    glm::mat4 view() const;
    glm::mat4 projection(float aspect) const;  // near and far planes follow the distance

    // The whole domain [0, size] in view from the current direction, at a distance that fits its
    // bounding sphere in the field of view.
    void fit(const Vec<3>& size);
    void orbit(float dx_px, float dy_px);      // 0.4 degrees a pixel; elevation kept within +-89
    void pan(float dx_px, float dy_px, float viewport_h_px);  // the target moves with the pointer
    void zoom(float wheel_steps);              // 12 % nearer a step
};

// Preset views by name: "front" (along -z), "side" (along -x), "top" (down -y), "corner" (the default).
// false for an unknown name.
bool preset_view(const std::string& name, Camera3D& camera);

// "AZ,EL,DIST" (degrees, degrees, metres) as --camera takes it; DIST may be omitted. false, with
// camera untouched, when the text is not that.
bool parse_camera(const std::string& text, Camera3D& camera);

}  // namespace aq::gui
