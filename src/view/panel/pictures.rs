//! The models' pictures as the Models window shows them: each PNG decoded in the background into
//! a small texture of the panels' egui context, decoded again when its model is saved again.

use bevy::asset::RenderAssetUsages;
use bevy::image::{CompressedImageFormats, ImageSampler, ImageType};
use bevy::prelude::*;
use bevy::tasks::{IoTaskPool, Task, futures::check_ready};
use bevy_egui::egui;
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::time::SystemTime;

/// The largest side of a picture as the window keeps it, in pixels: a row shows it at 48 points.
const KEPT_PIXELS: u32 = 96;

/// The pictures decoded so far, as textures of the panels' egui context.
#[derive(Resource, Default)]
pub struct Thumbnails {
    shown: HashMap<PathBuf, (SystemTime, egui::TextureHandle)>,
    decoding: HashMap<PathBuf, (SystemTime, Task<Option<egui::ColorImage>>)>,
}

impl Thumbnails {
    /// The picture at `path` of a model saved at `saved`, once decoded: the first call starts
    /// decoding it in the background, a later one for a newer save decodes it again.
    pub fn texture(&mut self, ctx: &egui::Context, path: &Path, saved: SystemTime) -> Option<egui::TextureId> {
        if let Some((when, texture)) = self.shown.get(path)
            && *when == saved
        {
            return Some(texture.id());
        }
        match self.decoding.get_mut(path) {
            Some((when, task)) if *when == saved => {
                let decoded = check_ready(task)?;
                self.decoding.remove(path);
                // An unreadable picture is left out; the row keeps its grey square.
                let texture = ctx.load_texture(path.display().to_string(), decoded?, egui::TextureOptions::LINEAR);
                let id = texture.id();
                self.shown.insert(path.to_path_buf(), (saved, texture));
                Some(id)
            }
            _ => {
                let file = path.to_path_buf();
                let task = IoTaskPool::get().spawn(async move { decode(&file) });
                self.decoding.insert(path.to_path_buf(), (saved, task));
                self.shown.get(path).map(|(_, texture)| texture.id())
            }
        }
    }
}

/// A PNG as a picture of at most [`KEPT_PIXELS`] a side.
fn decode(path: &Path) -> Option<egui::ColorImage> {
    let bytes = std::fs::read(path).ok()?;
    let image = Image::from_buffer(
        &bytes,
        ImageType::Extension("png"),
        CompressedImageFormats::NONE,
        true,
        ImageSampler::Default,
        RenderAssetUsages::MAIN_WORLD,
    )
    .ok()?;
    let small = image.try_into_dynamic().ok()?.thumbnail(KEPT_PIXELS, KEPT_PIXELS).to_rgba8();
    let size = [small.width() as usize, small.height() as usize];
    Some(egui::ColorImage::from_rgba_unmultiplied(size, small.as_raw()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_thumbnail_is_kept_small_and_an_unreadable_one_is_left_out() {
        let class = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/class");
        let seesaw = decode(&class.join("Seesaw/thumbnail.png")).expect("Blocks' picture decodes");
        assert_eq!(seesaw.size, [KEPT_PIXELS as usize; 2], "a 128-pixel picture kept at 96");
        assert!(seesaw.pixels.iter().any(|p| p.r() > p.b() + 60), "the seesaw's red board is in it");
        assert!(decode(&class.join("Seesaw/model.obj")).is_none());
        assert!(decode(&class.join("nothing.png")).is_none());
    }
}
