//! A scene's terrain features along x: the world body's geoms other than planes (the stairs,
//! ramps and heightfields of models/terrain), for the fall report. Which feature lies under a
//! point, and whether a foot sphere rests on the corner of a flat box top.

use mujoco_rs::prelude::*;

/// One terrain geom.
#[derive(Debug, Clone, PartialEq)]
pub struct Feature {
    pub name: String,
    /// World x-extent [start, end], m.
    pub x: [f64; 2],
    /// Height of the top face of an axis-aligned box, m (`None` for ramps and heightfields).
    pub flat_top: Option<f64>,
}

/// The terrain features of a scene.
#[derive(Debug, Clone, PartialEq)]
pub struct Terrain {
    pub features: Vec<Feature>,
}

/// Half-extent along world x of a box of half-sizes `size` rotated by unit quaternion `q`.
fn box_half_x(size: [f64; 3], q: [f64; 4]) -> f64 {
    let [w, x, y, z] = q;
    // First row of the rotation matrix.
    let row = [
        1.0 - 2.0 * (y * y + z * z),
        2.0 * (x * y - w * z),
        2.0 * (x * z + w * y),
    ];
    (0..3).map(|i| row[i].abs() * size[i]).sum()
}

impl Terrain {
    /// The world body's boxes and heightfields of `model`.
    pub fn new(model: &MjModel) -> Self {
        let mut features = Vec::new();
        for g in 0..model.geom_type().len() {
            if model.geom_bodyid()[g] != 0 {
                continue;
            }
            let (pos, size, quat) = (
                model.geom_pos()[g],
                model.geom_size()[g],
                model.geom_quat()[g],
            );
            let (half, flat_top) = match model.geom_type()[g] {
                MjtGeomBase::mjGEOM_BOX => {
                    let level = quat[1] == 0.0 && quat[2] == 0.0 && quat[3] == 0.0;
                    (box_half_x(size, quat), level.then_some(pos[2] + size[2]))
                }
                MjtGeomBase::mjGEOM_HFIELD => {
                    let Ok(id) = usize::try_from(model.geom_dataid()[g]) else {
                        continue;
                    };
                    (model.hfield_size()[id][0], None)
                }
                _ => continue,
            };
            let name = model
                .id_to_name(MjtObjBase::mjOBJ_GEOM, g)
                .map_or_else(|| format!("geom {g}"), str::to_owned);
            features.push(Feature {
                name,
                x: [pos[0] - half, pos[0] + half],
                flat_top,
            });
        }
        Self { features }
    }

    /// The feature whose x-extent holds `x` (the narrowest, where they overlap); "floor" where
    /// none does.
    pub fn under(&self, x: f64) -> &str {
        self.features
            .iter()
            .filter(|f| (f.x[0]..=f.x[1]).contains(&x))
            .min_by(|a, b| (a.x[1] - a.x[0]).total_cmp(&(b.x[1] - b.x[0])))
            .map_or("floor", |f| f.name.as_str())
    }

    /// The flat box whose top edge a foot sphere of `radius` centred at `foot` = [x, z] rests
    /// on: the centre beyond the edge by at most `radius`, and no higher than the sphere
    /// touching the corner from above allows.
    pub fn corner(&self, foot: [f64; 2], radius: f64) -> Option<&Feature> {
        self.features.iter().find(|f| {
            let Some(top) = f.flat_top else { return false };
            let past = (f.x[0] - foot[0]).max(foot[0] - f.x[1]);
            (0.0..=radius).contains(&past)
                && foot[1] <= top + radius + 1e-3
                && foot[1] >= top - radius
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn features_are_found_by_x_and_corners_by_the_edge() {
        let xml = r#"<mujoco><worldbody>
            <geom name="floor" type="plane" size="0 0 0.05"/>
            <geom name="stair" type="box" pos="0.5 0 0.025" size="0.2 0.25 0.025"/>
            <geom name="ramp" type="box" pos="1.5 0 0" quat="0.9659258 0 -0.2588190 0" size="0.2 0.25 0.05"/>
            <body><geom name="foot" type="sphere" size="0.01"/></body>
        </worldbody></mujoco>"#;
        let model = MjModel::from_xml_string(xml).unwrap();
        let t = Terrain::new(&model);
        assert_eq!(t.features.len(), 2, "{t:?}");
        assert_eq!(t.under(0.4), "stair");
        assert_eq!(t.under(1.0), "floor");
        assert_eq!(t.under(1.5), "ramp");
        let ramp = &t.features[1];
        // A 30° rotation: 0.2 cos 30° + 0.05 sin 30°.
        let half = 0.2 * 30f64.to_radians().cos() + 0.05 * 30f64.to_radians().sin();
        assert!(
            (ramp.x[1] - ramp.x[0] - 2.0 * half).abs() < 1e-6,
            "{ramp:?}"
        );
        assert_eq!(ramp.flat_top, None);
        // The stair's top is at 0.05, its right edge at 0.7; a 1 cm foot sphere.
        assert_eq!(t.corner([0.704, 0.059], 0.01).unwrap().name, "stair");
        assert_eq!(t.corner([0.296, 0.059], 0.01).unwrap().name, "stair");
        assert!(t.corner([0.69, 0.06], 0.01).is_none(), "on the top face");
        assert!(t.corner([0.715, 0.06], 0.01).is_none(), "past the corner");
        assert!(
            t.corner([0.704, 0.01], 0.01).is_none(),
            "on the floor below"
        );
    }
}
