"""Drawing the environments: the fish from above with fishtools.animate's
geometry (head outline, links, fin, in the earth frame from the FMU's pose
and joint angles), the path of the head, and the task's targets or set
points.

``rgb_array`` draws into an off-screen matplotlib figure (the Agg canvas,
without pyplot, so no global backend is changed) and returns an HxWx3
uint8 array. ``human`` opens a pyplot window; where pyplot's backend is
not an interactive one (no display), it warns once and draws nothing.
As in fishtools.animate, north is to the right and east down.
"""

from __future__ import annotations

import math

import numpy as np

from ..animate import fin_bar, head_outline, tail_points, to_earth

#: Figure size in inches and resolution: 480 x 360 pixels.
SIZE = (6.0, 4.5)
DPI = 80

_NON_INTERACTIVE = {"agg", "pdf", "ps", "svg", "pgf", "cairo", "template"}


def display_available() -> bool:
    """Whether pyplot's backend can show a window here."""
    import matplotlib.pyplot as plt

    return plt.get_backend().lower() not in _NON_INTERACTIVE


class Renderer:
    """One figure per environment, its artists updated at each frame."""

    def __init__(self, env, human: bool = False):
        self.env = env
        self.human = human
        self.fig = None
        if human:
            import gymnasium

            if not display_available():
                gymnasium.logger.warn(
                    "render_mode='human': no display (matplotlib's backend is not "
                    "interactive), nothing is shown; use render_mode='rgb_array'")
                return
            import matplotlib.pyplot as plt

            self.fig = plt.figure(figsize=SIZE, dpi=DPI)
        else:
            from matplotlib.backends.backend_agg import FigureCanvasAgg
            from matplotlib.figure import Figure

            self.fig = Figure(figsize=SIZE, dpi=DPI)
            FigureCanvasAgg(self.fig)
        self._outline = head_outline(env.geometry)
        self._build()

    def _build(self):
        from matplotlib.patches import Circle, Polygon

        env, fig = self.env, self.fig
        ax = fig.add_axes((0.13, 0.1, 0.83, 0.8))
        ax.set_xlabel("x (north) [m]")
        ax.set_ylabel("y (east) [m]")
        ax.set_aspect("equal", adjustable="box")
        ax.grid(True, alpha=0.3)
        self.ax = ax
        self.path, = ax.plot([], [], "-", color="0.5", lw=1.0)
        self.head = Polygon(self._outline, closed=True, fc="C1", ec="k", lw=1.0, alpha=0.9)
        ax.add_patch(self.head)
        self.tail, = ax.plot([], [], "-o", color="k", lw=2.0, ms=2.5)
        self.fin, = ax.plot([], [], "-", color="C3", lw=3.0, solid_capstyle="butt")
        self.aim, = ax.plot([], [], "--", color="C2", lw=1.0)
        self.text = ax.text(0.01, 0.98, "", transform=ax.transAxes, va="top", ha="left",
                            family="monospace", fontsize=8,
                            bbox=dict(fc="white", ec="0.7", alpha=0.85))
        self.circles = []
        scene = env._scene()
        for k, (tx, ty) in enumerate(scene.get("targets", [])):
            c = Circle((tx, ty), scene["radius"], fill=False, ec="C3", lw=1.0)
            ax.add_patch(c)
            ax.annotate(str(k + 1), (tx, ty), textcoords="offset points", xytext=(4, 4),
                        fontsize=8, color="C3")
            self.circles.append(c)
        ax.set_title(type(env).__name__, fontsize=10)
        self._view = None

    def reset(self):
        """A new episode: new targets, a new view."""
        if self.fig is None:
            return
        self.fig.clear()
        self._build()

    def draw(self):
        if self.fig is None:
            return None
        env = self.env
        p = env.pose()
        pose = np.array([[p["x"], p["y"], p["roll"], p["pitch"], p["yaw"]]])
        thetas = np.array([[p[j] for j in env.joints]])
        tail_b = tail_points(thetas, env.geometry)
        self.head.set_xy(to_earth(self._outline[None], pose)[0])
        tail = to_earth(tail_b, pose)[0]
        self.tail.set_data(tail[:, 0], tail[:, 1])
        fin = to_earth(fin_bar(tail_b, env.geometry), pose)[0]
        self.fin.set_data(fin[:, 0], fin[:, 1])
        trail = np.asarray(env._trail)
        self.path.set_data(trail[:, 0], trail[:, 1])
        scene = env._scene()
        L = env.body_length
        lines = [f"t = {env.time:5.1f} s  speed {100 * env._speed_mean:4.1f} cm/s",
                 f"energy {env._energy:6.1f} J"]
        points = [trail, tail]
        if "targets" in scene:
            k = scene["target"]
            for j, c in enumerate(self.circles):
                reached = j < k or (scene["done"] and j == k and env._distance <= env.radius)
                c.set_edgecolor("C2" if reached else "C3")
                c.set_linewidth(2.0 if j == k else 1.0)
            tx, ty = scene["targets"][k]
            self.aim.set_data([p["x"], tx], [p["y"], ty])
            points.append(np.asarray(scene["targets"]))
            lines.append(f"target {k + 1}/{len(scene['targets'])}  {env._distance:5.2f} m")
        if "heading" in scene:
            h = scene["heading"]
            self.aim.set_data([p["x"], p["x"] + L * math.cos(h)],
                              [p["y"], p["y"] + L * math.sin(h)])
            lines.append(f"set {math.degrees(h) % 360:5.1f} deg, "
                         f"{100 * scene['speed_setpoint']:4.1f} cm/s")
        self.text.set_text("\n".join(lines))
        self._frame(points, L, (p["x"], p["y"]), follow="heading" in scene)
        self.fig.canvas.draw()
        if self.human:
            import matplotlib.pyplot as plt

            plt.pause(1e-3)
            return None
        buf = np.asarray(self.fig.canvas.buffer_rgba())
        return np.ascontiguousarray(buf[..., :3])

    def _frame(self, points, L, centre, follow: bool):
        """The view: around the fish (following it) for the heading task; for
        the waypoint task the start and every target, widened when the fish
        leaves it."""
        ax = self.ax
        aspect = (0.8 * SIZE[1]) / (0.83 * SIZE[0])
        if follow:
            cx, cy = centre
            half = 2.0 * L
        else:
            pts = np.concatenate([np.asarray(q).reshape(-1, 2) for q in points])
            lo, hi = pts.min(axis=0) - 0.6 * L, pts.max(axis=0) + 0.6 * L
            if self._view is not None:
                lo, hi = np.minimum(lo, self._view[0]), np.maximum(hi, self._view[1])
            self._view = (lo, hi)
            cx, cy = 0.5 * (lo + hi)
            half = max(0.5 * (hi[0] - lo[0]), 0.5 * (hi[1] - lo[1]) / aspect)
        ax.set_xlim(cx - half, cx + half)
        ax.set_ylim(cy + aspect * half, cy - aspect * half)  # east down

    def close(self):
        if self.fig is not None and self.human:
            import matplotlib.pyplot as plt

            plt.close(self.fig)
        self.fig = None
