// The volume-preserving morph (see morph.h; SPEC §6).
#include "morph.h"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <Eigen/LU>
#include <Eigen/SVD>

#include <algorithm>
#include <chrono>
#include <cmath>

namespace aq {

namespace {

using Dense = Eigen::MatrixXd;

std::string key_name(const std::vector<std::string>& names, size_t k) {
    return k < names.size() && !names[k].empty() ? names[k] : "keyframe " + std::to_string(k);
}

// Each vertex's share of the faces' area normals, (1/D) sum over its faces of n_f S_f: the
// volume's gradient with respect to the vertex (exact in 2D, where area is quadratic).
template <int D> void vertex_gradients(const SimplexMesh<D>& m, const std::vector<Vec<D>>& face_normals, Dense& g, int col) {
    // g: (D V) x constraints; column `col` receives this interval's gradient.
    for (Index f = 0; f < m.n_faces(); ++f)
        for (int v : m.faces[size_t(f)])
            for (int a = 0; a < D; ++a) g(Index(v) * D + a, col) += face_normals[size_t(f)][a] / D;
}

// The first round's area normals at the fraction s of the way from key a to key b: each face's
// rotation between them (the rotation part of its deformation gradient, by polar decomposition),
// slerped from the identity, turns the start normal; the area goes linearly.
template <int D> std::vector<Vec<D>> rotated_normals(const SimplexMesh<D>& a, const SimplexMesh<D>& b, Real s) {
    std::vector<Vec<D>> out(size_t(a.n_faces()), Vec<D>::Zero());
    for (Index f = 0; f < a.n_faces(); ++f) {
        const Real sa = a.face_measure(f), sb = b.face_measure(f);
        const Real area = (1 - s) * sa + s * sb;
        if (!(sa > 0)) {
            out[size_t(f)] = (1 - s) * a.face_area_normal(f) + s * b.face_area_normal(f);
            continue;
        }
        const Vec<D> n0 = a.face_normal(f);
        const auto& face = a.faces[size_t(f)];
        if constexpr (D == 2) {
            const Vec<2> e0 = a.vertices[size_t(face[1])] - a.vertices[size_t(face[0])];
            const Vec<2> e1 = b.vertices[size_t(face[1])] - b.vertices[size_t(face[0])];
            const Real theta = std::atan2(e0.x() * e1.y() - e0.y() * e1.x(), e0.dot(e1));
            out[size_t(f)] = area * (Eigen::Rotation2D<Real>(s * theta) * n0);
        } else {
            const auto edge = [&](const SimplexMesh<3>& m, int i) { return Vec<3>(m.vertices[size_t(face[size_t(i)])] - m.vertices[size_t(face[0])]); };
            Eigen::Matrix3d from, to;
            from << edge(a, 1), edge(a, 2), n0;
            to << edge(b, 1), edge(b, 2), (sb > 0 ? b.face_normal(f) : n0);
            const Eigen::Matrix3d F = to * from.inverse();
            const Eigen::JacobiSVD<Eigen::Matrix3d> svd(F, Eigen::ComputeFullU | Eigen::ComputeFullV);
            Eigen::Matrix3d R = svd.matrixU() * svd.matrixV().transpose();
            if (R.determinant() < 0) {  // the nearest proper rotation
                Eigen::Matrix3d U = svd.matrixU();
                U.col(2) = -U.col(2);
                R = U * svd.matrixV().transpose();
            }
            const Eigen::Quaterniond q = Eigen::Quaterniond::Identity().slerp(s, Eigen::Quaterniond(R));
            out[size_t(f)] = area * (q * n0);
        }
    }
    return out;
}

template <int D> std::vector<Vec<D>> area_normals(const SimplexMesh<D>& m) {
    std::vector<Vec<D>> out(size_t(m.n_faces()));
    for (Index f = 0; f < m.n_faces(); ++f) out[size_t(f)] = m.face_area_normal(f);
    return out;
}

}  // namespace

template <int D> void check_keyframes(const std::vector<SimplexMesh<D>>& keys, const std::vector<std::string>& names) {
    if (keys.size() < 2) throw MorphError("a morph needs at least two keyframes; got " + std::to_string(keys.size()));
    const SimplexMesh<D>& k0 = keys.front();
    for (size_t k = 0; k < keys.size(); ++k) {
        const SimplexMesh<D>& m = keys[k];
        if (m.n_vertices() != k0.n_vertices() || m.n_faces() != k0.n_faces())
            throw MorphError(key_name(names, k) + " has " + std::to_string(m.n_vertices()) + " vertices and " +
                             std::to_string(m.n_faces()) + " faces, " + key_name(names, 0) + " has " +
                             std::to_string(k0.n_vertices()) + " vertices and " + std::to_string(k0.n_faces()) + " faces" +
                             ": keyframes need the same vertices and faces (make them with `aquaform keyframes`)");
        if (m.faces != k0.faces)
            throw MorphError(key_name(names, k) + " has the same counts as " + key_name(names, 0) +
                             " but other faces (connectivity): keyframes must be deformed copies of one mesh");
        for (const auto& x : m.vertices)
            if (!x.allFinite()) throw MorphError(key_name(names, k) + " has a coordinate that is not a finite number");
        const MeshCheck c = check(m);
        if (!c.closed)
            throw MorphError(key_name(names, k) + " is open (" + std::to_string(c.boundary_edges) + " boundary " +
                             (D == 2 ? "vertices" : "edges") + ", " + std::to_string(c.nonmanifold_edges) +
                             " non-manifold): a morph keeps a volume, which only a closed shape has");
        const Real v = m.signed_volume();
        Vec<D> lo = m.vertices.front(), hi = lo;
        for (const auto& x : m.vertices) {
            lo = lo.cwiseMin(x);
            hi = hi.cwiseMax(x);
        }
        const Real box = (hi - lo).prod();
        if (!(std::abs(v) > 1e-9 * box) || !(box > 0))
            throw MorphError(key_name(names, k) + " has zero " + (D == 2 ? "area" : "volume") + ": nothing to keep");
        if (v < 0)
            throw MorphError(key_name(names, k) + " is inside out (negative " + (D == 2 ? "area" : "volume") +
                             "): orient its faces outward");
    }
}

template <int D> std::vector<double> morph_goal_volumes(const std::vector<SimplexMesh<D>>& keys, int T) {
    const int n_keys = int(keys.size()), N = (n_keys - 1) * (T + 1) + 1;
    std::vector<double> goal(static_cast<size_t>(N));
    for (int f = 0; f < N; ++f) {
        const int k = std::min(f / (T + 1), n_keys - 2);
        const Real s = Real(f - k * (T + 1)) / (T + 1);
        goal[size_t(f)] = (1 - s) * keys[size_t(k)].signed_volume() + s * keys[size_t(k + 1)].signed_volume();
    }
    return goal;
}

template <int D> std::vector<SimplexMesh<D>> morph_linear(const std::vector<SimplexMesh<D>>& keys, int inbetweens) {
    const int T = inbetweens;
    std::vector<SimplexMesh<D>> frames;
    for (size_t k = 0; k + 1 < keys.size(); ++k)
        for (int s = 0; s <= T; ++s) {
            SimplexMesh<D> m = keys[k];
            const Real w = Real(s) / (T + 1);
            for (size_t i = 0; i < m.vertices.size(); ++i) m.vertices[i] = (1 - w) * keys[k].vertices[i] + w * keys[k + 1].vertices[i];
            frames.push_back(std::move(m));
        }
    frames.push_back(keys.back());
    return frames;
}

template <int D> MorphResult<D> morph_volume(const std::vector<SimplexMesh<D>>& keys, const MorphOptions<D>& o) {
    check_keyframes(keys);
    const int T = o.inbetweens;
    if (T < 1) throw MorphError("--inbetweens " + std::to_string(T) + ": expected at least 1");
    const int n_keys = int(keys.size()), N = (n_keys - 1) * (T + 1) + 1, V = int(keys.front().n_vertices());
    const Index n_cols = Index(V) * D;
    // Frames: keyframe k is frame k (T + 1); the others are unknowns, numbered in order.
    std::vector<int> unknown(static_cast<size_t>(N), -1);
    int n_u = 0;
    for (int f = 0; f < N; ++f)
        if (f % (T + 1) != 0) unknown[size_t(f)] = n_u++;
    std::vector<char> pinned(static_cast<size_t>(n_cols), 0);
    for (int p : o.pins) {
        if (p < 0 || p >= V) throw MorphError("pin " + std::to_string(p) + ": the keyframes have vertices 0.." + std::to_string(V - 1));
        for (int a = 0; a < D; ++a) pinned[size_t(p) * D + size_t(a)] = 1;
    }
    // Every frame's known values: keyframes for every column, all frames for the pinned ones
    // (they follow their keyframes linearly).
    Dense known = Dense::Zero(N, n_cols);
    const std::vector<SimplexMesh<D>> linear = morph_linear(keys, T);
    for (int f = 0; f < N; ++f)
        for (int i = 0; i < V; ++i)
            for (int a = 0; a < D; ++a) {
                const Index c = Index(i) * D + a;
                if (unknown[size_t(f)] < 0 || pinned[size_t(c)]) known(f, c) = linear[size_t(f)].vertices[size_t(i)][a];
            }

    // The time matrix A = P^T D2^T D2 P over the unknown frames and its right-hand side for every
    // column, from the second differences x^t - 2 x^(t+1) + x^(t+2) over the whole sequence.
    Dense A = Dense::Zero(n_u, n_u), b = Dense::Zero(n_u, n_cols);
    const Real w[3] = {1, -2, 1};
    for (int r = 0; r + 2 < N; ++r)
        for (int p = 0; p < 3; ++p) {
            const int up = unknown[size_t(r + p)];
            if (up < 0) continue;
            for (int q = 0; q < 3; ++q) {
                const int uq = unknown[size_t(r + q)];
                if (uq >= 0) A(up, uq) += w[p] * w[q];
                else b.row(up) -= w[p] * w[q] * known.row(r + q);
            }
        }
    const Eigen::LLT<Dense> llt(A);
    const Dense Y = llt.solve(b);
    const Dense Ainv = llt.solve(Dense::Identity(n_u, n_u));

    // Constraints: the first T intervals of every gap (volume), then the velocities.
    std::vector<int> vol_t;
    for (int t = 0; t + 1 < N; ++t)
        if (t % (T + 1) < T) vol_t.push_back(t);
    const int n_vol = int(vol_t.size()), n_vel = int(o.velocities.size());
    std::vector<Real> key_volume(static_cast<size_t>(n_keys));
    for (int k = 0; k < n_keys; ++k) key_volume[size_t(k)] = keys[size_t(k)].signed_volume();
    const auto dq = [&](int t) { return (key_volume[size_t(t / (T + 1) + 1)] - key_volume[size_t(t / (T + 1))]) / (T + 1); };
    // e_j = e_(t+1) - e_t over the unknown frames; the velocity constraints' the same.
    const auto frame_difference = [&](int t) {
        Eigen::VectorXd e = Eigen::VectorXd::Zero(n_u);
        if (unknown[size_t(t + 1)] >= 0) e[unknown[size_t(t + 1)]] += 1;
        if (unknown[size_t(t)] >= 0) e[unknown[size_t(t)]] -= 1;
        return e;
    };
    Dense Evel(n_u, n_vel);
    for (int k = 0; k < n_vel; ++k) {
        const MorphVelocity<D>& c = o.velocities[size_t(k)];
        if (c.vertex < 0 || c.vertex >= V || c.frame < 0 || c.frame + 1 >= N)
            throw MorphError("velocity constraint " + std::to_string(k) + ": vertex " + std::to_string(c.vertex) + ", frame " +
                             std::to_string(c.frame) + " is outside vertices 0.." + std::to_string(V - 1) + ", frames 0.." +
                             std::to_string(N - 2));
        Evel.col(k) = frame_difference(c.frame);
        if (Evel.col(k).isZero())
            throw MorphError("velocity constraint " + std::to_string(k) + " is between two keyframes, which are given");
        if (pinned[size_t(c.vertex) * D])
            throw MorphError("velocity constraint " + std::to_string(k) + " is on pinned vertex " + std::to_string(c.vertex));
    }
    const Dense AEvel = Ainv * Evel;

    MorphResult<D> result;
    result.goal_volume = morph_goal_volumes(keys, T);
    std::vector<SimplexMesh<D>> frames = linear;
    const auto volume_error = [&](const std::vector<SimplexMesh<D>>& fr) {
        Real worst = 0;
        for (int f = 0; f < N; ++f) {
            const Real g = result.goal_volume[size_t(f)];
            worst = std::max(worst, std::abs(fr[size_t(f)].signed_volume() - g) / std::abs(g));
        }
        return worst;
    };
    const SimplexMesh<D>& topology = keys.front();
    // e1_j, e0_j: the unknown frames t + 1 and t of volume interval j (zero where a keyframe).
    Dense E1 = Dense::Zero(n_u, n_vol), E0 = Dense::Zero(n_u, n_vol);
    for (int j = 0; j < n_vol; ++j) {
        const int t = vol_t[size_t(j)];
        if (unknown[size_t(t + 1)] >= 0) E1(unknown[size_t(t + 1)], j) = 1;
        if (unknown[size_t(t)] >= 0) E0(unknown[size_t(t)], j) = 1;
    }
    const Dense AE1 = Ainv * E1, AE0 = Ainv * E0;
    const Dense A11 = E1.transpose() * AE1, A10 = E1.transpose() * AE0, A01 = E0.transpose() * AE1, A00 = E0.transpose() * AE0;
    const int n_vrows = n_vel * D;
    std::vector<Index> vrow_col(static_cast<size_t>(n_vrows));
    std::vector<int> vrow_k(static_cast<size_t>(n_vrows));
    for (int k = 0; k < n_vel; ++k)
        for (int a = 0; a < D; ++a) {
            vrow_col[size_t(k * D + a)] = Index(o.velocities[size_t(k)].vertex) * D + a;
            vrow_k[size_t(k * D + a)] = k;
        }
    const auto zero_pinned = [&](Dense& g) {
        for (Index c = 0; c < n_cols; ++c)
            if (pinned[size_t(c)]) g.row(c).setZero();
    };
    for (int round = 0; round < o.max_rounds; ++round) {
        const auto t0 = std::chrono::steady_clock::now();
        // Interval j's constraint: sum over columns of G1 x^(t+1) - G0 x^t = rho_j. The first
        // round linearizes on the midpoint shape from the faces' rotations (G0 = G1, SPEC §6).
        // Later rounds take Newton's step from the last solution x_p: the volume's gradient at
        // each end, rho = dq - (V(x_p^(t+1)) - V(x_p^t)) + G1 x_p^(t+1) - G0 x_p^t. (SPEC's
        // re-linearization on the last midpoint stalls at 0.5 % on a 2D rotation; docs/design.md.)
        Dense G1 = Dense::Zero(n_cols, n_vol), G0;
        Eigen::VectorXd rho(n_vol);
        if (round == 0) {
            for (int j = 0; j < n_vol; ++j) {
                const int t = vol_t[size_t(j)], k = t / (T + 1);
                vertex_gradients(topology, rotated_normals(keys[size_t(k)], keys[size_t(k + 1)], (Real(t - k * (T + 1)) + 0.5) / (T + 1)),
                                 G1, j);
                rho[j] = dq(t);
            }
            G0 = G1;
        } else {
            G0 = Dense::Zero(n_cols, n_vol);
            std::vector<Dense> grad(static_cast<size_t>(N));  // each frame's volume gradient, as one column
            for (int f = 0; f < N; ++f) {
                grad[size_t(f)] = Dense::Zero(n_cols, 1);
                vertex_gradients(topology, area_normals(frames[size_t(f)]), grad[size_t(f)], 0);
            }
            for (int j = 0; j < n_vol; ++j) {
                const int t = vol_t[size_t(j)];
                G1.col(j) = grad[size_t(t + 1)].col(0);
                G0.col(j) = grad[size_t(t)].col(0);
                Real g1x = 0, g0x = 0;
                for (int i = 0; i < V; ++i)
                    for (int a = 0; a < D; ++a) {
                        g1x += G1(Index(i) * D + a, j) * frames[size_t(t + 1)].vertices[size_t(i)][a];
                        g0x += G0(Index(i) * D + a, j) * frames[size_t(t)].vertices[size_t(i)][a];
                    }
                rho[j] = dq(t) - (frames[size_t(t + 1)].signed_volume() - frames[size_t(t)].signed_volume()) + g1x - g0x;
            }
        }
        Eigen::VectorXd rhs(n_vol + n_vrows);
        for (int j = 0; j < n_vol; ++j) {
            const int t = vol_t[size_t(j)];
            rhs[j] = rho[j] - G1.col(j).dot(known.row(t + 1).transpose()) + G0.col(j).dot(known.row(t).transpose());
        }
        for (int r = 0; r < n_vrows; ++r) {
            const MorphVelocity<D>& c = o.velocities[size_t(vrow_k[size_t(r)])];
            const Index col = vrow_col[size_t(r)];
            rhs[n_vol + r] = c.v[int(col % D)] - (known(c.frame + 1, col) - known(c.frame, col));
        }
        zero_pinned(G1);
        zero_pinned(G0);
        // The Schur complement S = sum over columns of a_j^T A^-1 a_k, a_j = G1_j e1_j - G0_j e0_j.
        Dense S(n_vol + n_vrows, n_vol + n_vrows);
        S.topLeftCorner(n_vol, n_vol) = A11.cwiseProduct(G1.transpose() * G1) - A10.cwiseProduct(G1.transpose() * G0) -
                                        A01.cwiseProduct(G0.transpose() * G1) + A00.cwiseProduct(G0.transpose() * G0);
        for (int r = 0; r < n_vrows; ++r) {
            const int k = vrow_k[size_t(r)];
            const Index col = vrow_col[size_t(r)];
            for (int j = 0; j < n_vol; ++j) {
                const Real v = G1(col, j) * E1.col(j).dot(AEvel.col(k)) - G0(col, j) * E0.col(j).dot(AEvel.col(k));
                S(j, n_vol + r) = S(n_vol + r, j) = v;
            }
            for (int r2 = 0; r2 < n_vrows; ++r2)
                S(n_vol + r, n_vol + r2) = vrow_col[size_t(r2)] == col ? Evel.col(k).dot(AEvel.col(vrow_k[size_t(r2)])) : 0;
        }
        // less what the unconstrained solution Y already gives.
        const Dense E1Y = E1.transpose() * Y, E0Y = E0.transpose() * Y;  // n_vol x n_cols
        for (int j = 0; j < n_vol; ++j) rhs[j] -= E1Y.row(j).dot(G1.col(j).transpose()) - E0Y.row(j).dot(G0.col(j).transpose());
        for (int r = 0; r < n_vrows; ++r) rhs[n_vol + r] -= Evel.col(vrow_k[size_t(r)]).dot(Y.col(vrow_col[size_t(r)]));
        const Eigen::VectorXd lambda = S.fullPivLu().solve(rhs);
        // x = Y + A^-1 (sum_j lambda_j a_j).
        Dense U = Y + AE1 * lambda.head(n_vol).asDiagonal() * G1.transpose() - AE0 * lambda.head(n_vol).asDiagonal() * G0.transpose();
        for (int r = 0; r < n_vrows; ++r) U.col(vrow_col[size_t(r)]) += AEvel.col(vrow_k[size_t(r)]) * lambda[n_vol + r];
        for (int f = 0; f < N; ++f) {
            const int uf = unknown[size_t(f)];
            if (uf < 0) continue;
            for (int i = 0; i < V; ++i)
                for (int a = 0; a < D; ++a) {
                    const Index c = Index(i) * D + a;
                    frames[size_t(f)].vertices[size_t(i)][a] = pinned[size_t(c)] ? known(f, c) : U(uf, c);
                }
        }
        result.ms_rounds.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
        result.rounds = round + 1;
        result.worst_error = volume_error(frames);
        result.round_errors.push_back(result.worst_error);
        if (result.worst_error <= o.tolerance) break;
    }
    result.frames = std::move(frames);
    return result;
}

template MorphResult<2> morph_volume<2>(const std::vector<SimplexMesh<2>>&, const MorphOptions<2>&);
template MorphResult<3> morph_volume<3>(const std::vector<SimplexMesh<3>>&, const MorphOptions<3>&);
template std::vector<double> morph_goal_volumes<2>(const std::vector<SimplexMesh<2>>&, int);
template std::vector<double> morph_goal_volumes<3>(const std::vector<SimplexMesh<3>>&, int);
template std::vector<SimplexMesh<2>> morph_linear<2>(const std::vector<SimplexMesh<2>>&, int);
template std::vector<SimplexMesh<3>> morph_linear<3>(const std::vector<SimplexMesh<3>>&, int);
template void check_keyframes<2>(const std::vector<SimplexMesh<2>>&, const std::vector<std::string>&);
template void check_keyframes<3>(const std::vector<SimplexMesh<3>>&, const std::vector<std::string>&);

}  // namespace aq
